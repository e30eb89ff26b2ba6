// Every validation error path of the campaign schema: each problem names the file, the JSON
// pointer and the value, and all problems of a file are reported together.
#include <gtest/gtest.h>

#include "campaign/campaign.hpp"
#include "test_support.hpp"

using namespace jamflow::campaign;
using jamflow::testing::ScratchDir;
using jamflow::testing::write_text;

namespace {

std::vector<Problem> problems_of(const ScratchDir& d, const std::string& text, const std::string& name = "c.json") {
  write_text(d / name, text);
  try {
    load_campaigns(d / name);
  } catch (const InputError& e) {
    return e.problems;
  }
  return {};
}

struct Case {
  const char* text;
  const char* pointer;
  const char* message;  ///< substring of the message
  const char* value;    ///< the value as JSON text ("" = not checked)
};

}  // namespace

TEST(Validation, EachErrorPathNamesPointerValueAndReason) {
  const std::vector<Case> cases = {
      {R"({"name": "x", )", "/", "not valid JSON", ""},
      {R"([1, 2])", "/", "a campaign is a JSON object", "[1,2]"},
      {R"({"name": "x", "sweeps": {}})", "/sweeps", "unknown key \"sweeps\" (did you mean \"sweep\"?)", "{}"},
      {R"({"name": "x", "phi": 0.8})", "/phi", "parameters belong in \"base\"", "0.8"},
      {R"({"base": {"N": 64}})", "/", "missing \"name\"", ""},
      {R"({"name": "a b"})", "/name", "letters, digits", "\"a b\""},
      {R"({"name": "x", "description": 3})", "/description", "must be a string", "3"},
      {R"({"name": "x", "base": [1]})", "/base", "object of parameters", "[1]"},
      {R"({"name": "x", "base": {"ph": 0.8}})", "/base/ph", "unknown key \"ph\" (did you mean \"phi\"?)", "0.8"},
      {R"({"name": "x", "base": {"phi": "dense"}})", "/base/phi", "expected a number", "\"dense\""},
      {R"({"name": "x", "base": {"phi": 1.2}})", "/base/phi", "area fraction must lie in (0, 1)", "1.2"},
      {R"({"name": "x", "base": {"N": 64.5}})", "/base/N", "integer", "64.5"},
      {R"({"name": "x", "base": {"dispersity": "poly"}})", "/base/dispersity", "expected one of", "\"poly\""},
      {R"({"name": "x", "base": {"predecessor": "abc"}})", "/base/predecessor", "continuation protocol", "\"abc\""},
      {R"({"name": "x", "base": {"e": 0.9, "dt": 0.5}})", "/base/dt", "below t_c/5", "0.5"},
      {R"({"name": "x", "sweep": [1]})", "/sweep", "a sweep node is an object", "[1]"},
      {R"({"name": "x", "sweep": {"product": []}})", "/sweep/product", "non-empty list", "[]"},
      {R"({"name": "x", "sweep": {"product": [{"phi": [0.8], "e": [0.9]}]}})", "/sweep/product/0", "exactly one parameter key", ""},
      {R"({"name": "x", "sweep": {"product": [{"tua_c": [1e-3]}]}})", "/sweep/product/0/tua_c", "did you mean \"tau_c\"", "[0.001]"},
      {R"({"name": "x", "sweep": {"product": [{"phi": 0.8}]}})", "/sweep/product/0/phi", "an axis value is a list", "0.8"},
      {R"({"name": "x", "sweep": {"product": [{"phi": []}]}})", "/sweep/product/0/phi", "at least one value", "[]"},
      {R"({"name": "x", "sweep": {"product": [{"phi": [0.8, 1.5]}]}})", "/sweep/product/0/phi/1", "area fraction", "1.5"},
      {R"({"name": "x", "sweep": {"product": [{"phi": {"range": {"start": 0.8, "stop": 0.85}}}]}})", "/sweep/product/0/phi/range", "missing \"step\"", ""},
      {R"({"name": "x", "sweep": {"product": [{"phi": {"range": {"start": 0.8, "stop": 0.85, "stepp": 0.01, "step": 0.01}}}]}})", "/sweep/product/0/phi/range/stepp", "did you mean \"step\"", "0.01"},
      {R"({"name": "x", "sweep": {"product": [{"phi": {"range": {"start": 0.8, "stop": 0.85, "step": 0}}}]}})", "/sweep/product/0/phi/range/step", "must not be zero", "0"},
      {R"({"name": "x", "sweep": {"product": [{"phi": {"range": {"start": 0.8, "stop": 0.7, "step": 0.01}}}]}})", "/sweep/product/0/phi/range", "the range is empty", ""},
      {R"({"name": "x", "sweep": {"product": [{"phi": {"range": {"start": "a", "stop": 0.7, "step": 0.01}}}]}})", "/sweep/product/0/phi/range/start", "must be a number", "\"a\""},
      {R"({"name": "x", "sweep": {"product": [{"tau_c": {"logrange": {"start": 0, "stop": 1e-5, "num": 3}}}]}})", "/sweep/product/0/tau_c/logrange", "start > 0", ""},
      {R"({"name": "x", "sweep": {"product": [{"tau_c": {"logrange": {"start": 1e-3, "stop": 1e-5, "num": 2.5}}}]}})", "/sweep/product/0/tau_c/logrange/num", "integer", "2.5"},
      {R"({"name": "x", "sweep": {"product": [{"phi": {"range": {"start": 0.8, "stop": 1.2, "step": 0.1}}}]}})", "/sweep/product/0/phi", "area fraction", ""},
      {R"({"name": "x", "sweep": {"zip": [{"phi": [0.8, 0.81]}, {"e": [0.9]}]}})", "/sweep/zip/1", "equal lengths", ""},
      {R"({"name": "x", "sweep": {"product": [{"phi": [0.8]}, {"phi": [0.81]}]}})", "/sweep/product/1/phi", "swept by two axes", "[0.81]"},
      {R"({"name": "x", "replicas": 0})", "/replicas", "at least 1", "0"},
      {R"({"name": "x", "replicas": "two"})", "/replicas", "integer n >= 1 or a list", "\"two\""},
      {R"({"name": "x", "replicas": [1, -2]})", "/replicas/1", "non-negative integer", "-2"},
      {R"({"name": "x", "replicas": [3, 3]})", "/replicas/1", "listed twice", "3"},
      {R"({"name": "x", "replicas": 2, "sweep": {"product": [{"seed": [1, 2]}]}})", "/replicas", "also a sweep axis", "2"},
      {R"({"name": "x", "overrides": {}})", "/overrides", "a list of", "{}"},
      {R"({"name": "x", "overrides": [{"where": {}, "set": {}, "if": 1}]})", "/overrides/0/if", "unknown key \"if\"", "1"},
      {R"({"name": "x", "overrides": [{"set": {"N": 64}}]})", "/overrides/0/where", "must be an object", ""},
      {R"({"name": "x", "overrides": [{"where": {"phi": {"min": "a"}}, "set": {}}]})", "/overrides/0/where/phi", "range match", ""},
      {R"({"name": "x", "overrides": [{"where": {"phii": 0.8}, "set": {}}]})", "/overrides/0/where/phii", "did you mean \"phi\"", "0.8"},
      {R"({"name": "x", "overrides": [{"where": {}, "set": {"strain_sample": -1}}]})", "/overrides/0/set/strain_sample", "must be > 0", "-1"},
      {R"({"name": "x", "protocol": "chain"})", "/protocol", "\"independent\" or \"continuation\"", "\"chain\""},
      {R"({"name": "x", "protocol": "continuation", "sweep": {"product": [{"tau_c": [1e-3]}]}})", "/protocol", "continuation axis \"phi\" is not swept", ""},
      {R"({"name": "x", "continuation_axis": 3})", "/continuation_axis", "must be a parameter key", "3"},
      {R"({"name": "x", "run": 3})", "/run", "execution controls", "3"},
      {R"({"name": "x", "run": {"strain_sample": 4}})", "/run/strain_sample", "belong in \"base\"", "4"},
      {R"({"name": "x", "run": {"checkpoint_interval": 4}})", "/run/checkpoint_interval", "did you mean \"checkpoint_interval_s\"", "4"},
      {R"({"name": "x", "run": {"checkpoint_interval_s": -1}})", "/run/checkpoint_interval_s", "positive number", "-1"},
      {R"({"name": "x", "run": {"slurm": {"partiton": "ci"}}})", "/run/slurm/partiton", "did you mean \"partition\"", "\"ci\""},
      {R"({"name": "x", "run": {"slurm": {"bundle": 0}}})", "/run/slurm/bundle", "integer >= 1", "0"},
      {R"({"name": "x", "run": {"slurm": {"extra": [1]}}})", "/run/slurm/extra", "list of sbatch option strings", "[1]"},
      {R"({"name": "x", "include": "a.json"})", "/include", "non-empty list", "\"a.json\""},
      {R"({"name": "x", "include": ["missing.json"]})", "/include/0", "no such file", "\"missing.json\""},
      {R"({"name": "x", "include": ["c.json"]})", "/include", "include cycle", ""},
      {R"({"include": ["d.json"], "base": {"N": 64}})", "/base", "no runs of its own", ""},
  };
  ScratchDir d;
  write_text(d / "d.json", R"({"name": "d"})");
  for (const auto& c : cases) {
    const auto ps = problems_of(d, c.text);
    ASSERT_FALSE(ps.empty()) << "accepted: " << c.text;
    const bool found = std::any_of(ps.begin(), ps.end(), [&](const Problem& p) {
      return p.pointer == c.pointer && p.message.find(c.message) != std::string::npos &&
             (std::string(c.value).empty() || p.value == c.value);
    });
    std::string all;
    for (const auto& p : ps) all += "\n  " + format_problem(p);
    EXPECT_TRUE(found) << c.text << "\nexpected " << c.pointer << " = " << c.value << ": " << c.message << "\ngot:" << all;
    for (const auto& p : ps) EXPECT_EQ(p.file, (d / "c.json").string()) << all;
  }
}

TEST(Validation, AllProblemsOfAFileAtOnceOnePerIssue) {
  ScratchDir d;
  const auto ps = problems_of(d, R"({"name": "x", "base": {"ph": 0.8, "e": 2},
    "sweep": {"product": [{"tau_c": [1e-3, -1, -2]}]}, "replicas": 0})");
  ASSERT_EQ(ps.size(), 5u);
  EXPECT_EQ(ps[0].pointer, "/base/e");  // keys in JSON (sorted) order
  EXPECT_EQ(ps[1].pointer, "/base/ph");
  EXPECT_EQ(ps[2].pointer, "/sweep/product/0/tau_c/1");
  EXPECT_EQ(ps[3].pointer, "/sweep/product/0/tau_c/2");
  EXPECT_EQ(ps[4].pointer, "/replicas");
  EXPECT_EQ(format_problem(ps[1]), (d / "c.json").string() + ": /base/ph = 0.8: unknown key \"ph\" (did you mean \"phi\"?)");
}

TEST(Validation, ProblemsInIncludedFilesNameThatFile) {
  ScratchDir d;
  write_text(d / "sub/bad.json", R"({"name": "bad", "base": {"N": "many"}})");
  write_text(d / "sub/good.json", R"({"name": "good"})");
  write_text(d / "sub/dup.json", R"({"name": "good"})");
  const auto ps = problems_of(d, R"({"include": ["sub/good.json", "sub/bad.json", "sub/dup.json"]})", "all.json");
  ASSERT_EQ(ps.size(), 2u);
  EXPECT_EQ(ps[0].file, (d / "sub/bad.json").string());
  EXPECT_EQ(ps[0].pointer, "/base/N");
  EXPECT_EQ(ps[1].file, (d / "sub/dup.json").string());
  EXPECT_NE(ps[1].message.find("two campaigns are named \"good\""), std::string::npos) << ps[1].message;
}

TEST(Validation, AValidCampaignHasNoProblems) {
  ScratchDir d;
  EXPECT_TRUE(problems_of(d, R"({"name": "P_eta_poly_e0.9-quick", "description": "example of the schema",
    "base": {"N": 512, "dispersity": "bi", "e": 0.9, "strain_equil": 2, "strain_sample": 5},
    "sweep": {"product": [{"phi": {"range": {"start": 0.80, "stop": 0.85, "step": 0.005}}},
                          {"tau_c": [1.11e-3, 3.51e-4, 1.11e-4]}]},
    "replicas": 1, "overrides": [{"where": {"phi": {"min": 0.84}}, "set": {"strain_sample": 10}}],
    "run": {"checkpoint_interval_s": 60, "slurm": {"partition": "ci", "time": "1:00:00", "array_throttle": 4,
            "bundle": 2, "extra": ["--mem=1G"]}}})").empty());
}
