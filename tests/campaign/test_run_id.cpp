// Run identity: SHA-256 against FIPS 180-4 test vectors, canonical JSON, and ids that do not
// depend on key order or on how a number was spelt.
#include <gtest/gtest.h>

#include "campaign/campaign.hpp"
#include "campaign/run_identity.hpp"
#include "campaign/sha256.hpp"

using namespace jamflow::campaign;

TEST(Sha256, StandardTestVectors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex("abcdefghbcdefghicdefghijdefghijkefghijklfghijklmghijklmnhijklmnoijklmnopjklmnopqklmnopqrlmnopqrsmnopqrstnopqrstu"),
            "cf5b16a778af8380036ce59e7b0492370b249b11e8f07a51afac45037afee9d1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, PaddingBoundaries) {
  // 55, 56 and 64 bytes: the length field fits in the last block, needs a new one, fills one.
  EXPECT_EQ(sha256_hex(std::string(55, 'a')), "9f4390f8d30c2dd92ec9f095b65e2b9ae9b0a925a5258e241c9f1e910f734318");
  EXPECT_EQ(sha256_hex(std::string(56, 'a')), "b35439a4ac6f0948b6d6f9e3c6af0f5f590ce20f1bde7090ef7970686ec6738a");
  EXPECT_EQ(sha256_hex(std::string(64, 'a')), "ffe054fe7ae0cb6dc65c3af9b61d5209f439851db43d0ba5997337df154668eb");
}

TEST(Round12, CollapsesFloatingPointNoise) {
  EXPECT_NE(0.80 + 3 * 0.005, 0.815);
  EXPECT_EQ(round12(0.80 + 3 * 0.005), 0.815);
  EXPECT_EQ(round12(0.8150000000000001), 0.815);
  EXPECT_EQ(round12(1.11e-3), 1.11e-3);
  EXPECT_EQ(round12(123456789012345.0), 123456789012000.0);
  EXPECT_EQ(round12(0.0), 0.0);
}

TEST(CanonicalJson, SortedKeysShortestNumbers) {
  const auto j = nlohmann::json::parse(R"({"b": 1, "a": {"z": [0.815, 2.0], "y": "s"}, "c": 1e-06})");
  EXPECT_EQ(canonical_json(j), R"({"a":{"y":"s","z":[0.815,2.0]},"b":1,"c":1e-06})");
  EXPECT_EQ(canonical_json(nlohmann::json(-0.0)), canonical_json(nlohmann::json(0.0)));
}

TEST(RunId, IndependentOfKeyOrderAndDependentOnEveryValue) {
  const auto a = nlohmann::json::parse(R"({"N": 64, "phi": 0.815, "e": 0.9, "measure": ["stress"]})");
  const auto b = nlohmann::json::parse(R"({"measure": ["stress"], "e": 0.9, "phi": 0.815, "N": 64})");
  EXPECT_EQ(run_id(a), run_id(b));
  EXPECT_EQ(run_id(a).size(), 16u);
  EXPECT_EQ(run_id(a), sha256_hex(canonical_json(a)).substr(0, 16));
  auto c = a;
  c["phi"] = 0.8150000000000001;  // run_id hashes what it is given; rounding happens upstream
  EXPECT_NE(run_id(a), run_id(c));
  c["phi"] = round12(0.80 + 3 * 0.005);
  EXPECT_EQ(run_id(a), run_id(c));
  auto d = a;
  d["measure"] = {"stress", "contacts"};
  EXPECT_NE(run_id(a), run_id(d));
}
