// Long (label "long"): the crossover's bootstrap error agrees with the scatter of φ_× over
// independent synthetic realisations. 40 realisations: the fraction inside 1σ is
// 0.683 ± 3·sqrt(0.683·0.317/40) = ± 0.22, the mean squared pull 1 ± 4·sqrt(2/40).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "crossover_data.hpp"
#include "fits/fits.hpp"

using namespace jamflow::fits;
using namespace jamflow::fits::testing;

TEST(CrossoverLong, BootstrapErrorMatchesScatter) {
  constexpr int n = 40;
  int inside = 0;
  double pull2 = 0;
  for (int k = 0; k < n; ++k) {
    Rng rng(3000 + k);
    TableBuilder b;
    add_switching(b, 0.80, rng);
    FitRequest q;
    q.model = "crossover";
    const auto r = fit(b.t, q);
    const double pull = (r["phi_cross"]["value"].get<double>() - 0.80) / r["phi_cross"]["err"].get<double>();
    inside += std::abs(pull) <= 1;
    pull2 += pull * pull;
  }
  std::printf("crossover coverage: %d/%d inside 1 sigma, mean pull^2 %.3f\n", inside, n, pull2 / n);
  EXPECT_NEAR(inside / static_cast<double>(n), 0.6827, 3 * std::sqrt(0.6827 * 0.3173 / n));
  EXPECT_NEAR(pull2 / n, 1.0, 4 * std::sqrt(2.0 / n));
}
