// The JSON codec against hostile input (issue 10): nesting past the limit, numbers past the range of a
// double and subnormal ones, text that is not UTF-8, messages cut inside a character, answers with
// non-finite numbers, and cams past the output limits. Expected values come from the definitions (RFC 3629
// for UTF-8, IEEE 754 double range, the documented limits), not from the implementation's output.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "cyclo/api/cam.h"
#include "cyclo/api/operations.h"
#include "cyclo/api/performance.h"
#include "cyclo/api/reader.h"
#include "cyclo/camgen/cam.h"

namespace cyclo::api {
namespace {

std::string nested_arrays(std::size_t depth) { return std::string(depth, '[') + std::string(depth, ']'); }

TEST(ParseJson, NestingUpToTheLimitIsReadDeeperIsTooDeep) {
  EXPECT_EQ(parse_json(nested_arrays(kMaxJsonDepth)).size(), 1u);
  try {
    parse_json(nested_arrays(kMaxJsonDepth + 1));
    FAIL() << "accepted";
  } catch (const TooDeep& e) {
    EXPECT_EQ(e.code, code::kTooDeep);
    EXPECT_EQ(e.limit, kMaxJsonDepth);
    EXPECT_NE(std::string(e.what()).find("64"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("byte 65"), std::string::npos) << e.what();  // the 65th '['
  }
  // The issue's inputs: 70 000 arrays and 200 000 objects (a recursive walk of either overflows the stack).
  EXPECT_THROW(parse_json(nested_arrays(70000)), TooDeep);
  std::string objects = R"({"operating_point":{"rpm":)";
  for (int i = 0; i < 200000; ++i) objects += R"({"a":)";
  objects += "1" + std::string(200000, '}') + "}}";
  EXPECT_THROW(parse_json(objects), TooDeep);
  // Brackets inside strings are text, not nesting.
  EXPECT_NO_THROW(parse_json("{\"a\": \"" + std::string(1000, '[') + "\\\"[\"}"));
}

TEST(ParseJson, NumbersPastTheRangeOfADoubleAreRefusedByName) {
  const struct {
    const char* text;
    const char* pointer;
  } cases[] = {{R"({"operating_point":{"rpm":1e400}})", "/operating_point/rpm"},
               {R"({"a":[1,{"b":-2e308}]})", "/a/1/b"},
               {R"([0,1,[2,3,1e999]])", "/2/2"},
               {"1e309", ""}};
  for (const auto& c : cases) {
    try {
      parse_json(c.text);
      FAIL() << "accepted " << c.text;
    } catch (const FieldError& e) {
      EXPECT_EQ(e.code, code::kOutOfRange) << c.text;
      EXPECT_EQ(e.pointer, c.pointer) << c.text;
    }
  }
  // The largest double (1.7976931348623157e308) and the smallest normal one are numbers like any other.
  EXPECT_EQ(parse_json("[1.7976931348623157e308]")[0].get<double>(), std::numeric_limits<double>::max());
  EXPECT_EQ(parse_json("[2.2250738585072014e-308]")[0].get<double>(), std::numeric_limits<double>::min());
}

TEST(ParseJson, SubnormalInputsAreRefusedWhereTheyAreRead) {
  EXPECT_THROW(Reader::check_number(parse_json("1e-320"), "/x", {}), FieldError);
  EXPECT_THROW(Reader::check_number(parse_json("-4.9e-324"), "/x", {}), FieldError);
  EXPECT_EQ(Reader::check_number(parse_json("0"), "/x", {}), 0.0);
  EXPECT_EQ(Reader::check_number(parse_json("-0.0"), "/x", {}), 0.0);
  EXPECT_EQ(Reader::check_number(parse_json("2.2250738585072014e-308"), "/x", {}), std::numeric_limits<double>::min());
  try {
    run_performance(parse_json(R"({"operating_point":{"rpm":1e-320}})"));
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_EQ(e.pointer, "/operating_point/rpm");
  }
  // A normal but vanishing speed: the coefficients' reference rho A (omega R)^3 underflows (below about
  // 7e-101 rpm for the default rotor), refused by name rather than answered with 0/0.
  try {
    run_performance(parse_json(R"({"operating_point":{"rpm":1e-150}})"));
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_EQ(e.code, code::kOutOfRange);
    EXPECT_EQ(e.pointer, "/operating_point/rpm");
  }
  const json slow = run_performance(parse_json(R"({"operating_point":{"rpm":1e-6}})"));
  EXPECT_NO_THROW(require_finite(slow));
}

TEST(ParseJson, TextThatIsNotUtf8IsInvalidJsonWithAUtf8Message) {
  for (const std::string bad : {std::string("{\"a\":\"\xff\"}"), std::string("{\"a\":\"\xc0\xaf\"}"),
                                std::string("{\"a\":\"\xed\xa0\x80\"}"), std::string("{\"\xfe\":1}")}) {
    try {
      parse_json(bad);
      FAIL() << "accepted";
    } catch (const FieldError& e) {
      EXPECT_EQ(e.code, code::kInvalidJson);
      EXPECT_EQ(message_text(e.what(), 10000), e.what()) << "the message itself is UTF-8";
      EXPECT_NO_THROW((void)json(std::string(e.what())).dump());
    }
  }
}

TEST(MessageText, ReplacesBadBytesAndCutsOnACharacterBoundary) {
  EXPECT_EQ(message_text("abc"), "abc");
  EXPECT_EQ(message_text("a\xff" "b"), "a\xEF\xBF\xBD" "b");
  EXPECT_EQ(message_text("\xc0\xaf"), "\xEF\xBF\xBD\xEF\xBF\xBD");  // overlong '/': two bad bytes
  EXPECT_EQ(message_text("\xed\xa0\x80"), "\xEF\xBF\xBD\xEF\xBF\xBD\xEF\xBF\xBD");  // a UTF-16 surrogate
  EXPECT_EQ(message_text("\xf4\x90\x80\x80").substr(0, 3), "\xEF\xBF\xBD");  // past U+10FFFF
  EXPECT_EQ(message_text("\xe2\x82\xac"), "\xe2\x82\xac");  // the euro sign, three bytes, kept
  // 30 euro signs (90 bytes) cut to at most 20 bytes: 5 whole signs (15 bytes) and "...".
  std::string euros;
  for (int i = 0; i < 30; ++i) euros += "\xe2\x82\xac";
  const std::string cut = message_text(euros, 20);
  EXPECT_EQ(cut.size(), 18u);
  EXPECT_EQ(cut.substr(15), "...");
  EXPECT_EQ(message_text(cut, 100), cut);
  EXPECT_EQ(brief(json(euros), 20).size(), 19u);  // '"' + 5 signs + "..."
}

TEST(JsonText, NeverThrowsOnStringsThatAreNotUtf8) {
  const json doc = {{"path", "/healthz\x80"}, {"nested", {{"k", std::string("\xff\xfe")}}}};
  EXPECT_THROW((void)doc.dump(), json::type_error);  // what the access log did before
  const std::string text = json_text(doc);
  EXPECT_NE(text.find("/healthz\xEF\xBF\xBD"), std::string::npos) << text;
  EXPECT_NO_THROW(parse_json(text));
}

TEST(RequireFinite, NamesTheFirstNumberThatIsNot) {
  json doc = {{"mean", {{"ct", 0.25}, {"cp", 0.2}}}, {"z", {0.1, 0.2}}, {"none", nullptr}};
  EXPECT_NO_THROW(require_finite(doc));
  doc["z"][1] = std::nan("");
  try {
    require_finite(doc);
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_EQ(e.code, code::kInfeasible);
    EXPECT_NE(std::string(e.what()).find("/z/1"), std::string::npos) << e.what();
  }
}

// The estimate that refuses a cam before it is cut, against the cams camgen cuts.
// It errs high rather than low (the groove is counted at twice the uniform-curvature estimate): from 0.9
// to 1.3 times the mesh; for the 5 m plate at 1e-4 mm it was 95 340 against 89 720 generated.
TEST(CamSize, EstimateIsNearTheGeneratedMeshAndErrsHigh) {
  for (const char* cam : {R"({"bearing_od_mm": 10})", R"({"bearing_od_mm": 10, "chord_tolerance_mm": 0.002})",
                          R"({"bearing_od_mm": 10, "outer_diameter_mm": 600})"}) {
    const json body = {{"operating_point", {{"rpm", 600}, {"pitch", {{"amplitude_deg", 40}}}}},
                       {"hhc", {{{"harmonic", 3}, {"amplitude_deg", 2}, {"phase_deg", 10}}}},
                       {"cam", parse_json(cam)}};
    const CamSizeEstimate est = estimate_cam_size(decode_cam_request(body));
    const CamArtifacts art = run_cam(body);
    const double triangles = art.manifest["geometry"]["mesh"]["triangles"].get<double>();
    const double bytes =
        static_cast<double>(art.stl.size() + art.dxf.size() + art.svg.size() + art.departure_svg.size() + art.threemf.size());
    const double ratio = est.triangles / triangles, byte_ratio = static_cast<double>(est.bytes) / bytes;
    EXPECT_GE(ratio, 0.9) << cam << ": " << est.triangles << " vs " << triangles;
    EXPECT_LE(ratio, 1.3) << cam << ": " << est.triangles << " vs " << triangles;
    EXPECT_GE(byte_ratio, 0.7) << cam << ": " << est.bytes << " vs " << bytes;
    EXPECT_LE(byte_ratio, 1.5) << cam << ": " << est.bytes << " vs " << bytes;
  }
}

TEST(CamSize, ACamPastTheOutputLimitsIsRefusedBeforeItIsCut) {
  const json body = {{"cam", {{"bearing_od_mm", 10}, {"draft", true}}}};
  Limits small;
  small.max_cam_triangles = 1000;  // the default cam has about 5 000
  try {
    run_cam(body, small);
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_EQ(e.code, code::kOutputTooLarge);
    EXPECT_EQ(e.pointer, "/cam/chord_tolerance_mm");
    EXPECT_NE(std::string(e.what()).find("1000 triangles"), std::string::npos) << e.what();
  }
  Limits bytes;
  bytes.max_cam_bytes = 64u << 10;  // the default cam's files are about 370 kB
  EXPECT_THROW(run_cam(body, bytes), FieldError);
  // The issue's request (a 5 m plate at 1e-4 mm: 89 720 triangles, 6.1 MB when cut) at the defaults.
  const json huge = {{"cam", {{"bearing_od_mm", 10}, {"draft", true}, {"chord_tolerance_mm", 1e-4}, {"outer_diameter_mm", 5000}}}};
  EXPECT_GT(estimate_cam_size(decode_cam_request(huge)).triangles, Limits{}.max_cam_triangles);
  EXPECT_THROW(run_cam(huge), FieldError);
}

}  // namespace
}  // namespace cyclo::api

// The operations table the CLI and the service share: every operation is found by its name, decodes before it
// runs (validate refuses what run refuses, with the same pointer), and answers what its api function answers.
namespace {

TEST(Operations, TheTableNamesEachSharedOperationOnce) {
  std::vector<std::string> names;
  for (const auto& op : cyclo::api::operations()) names.push_back(op.name);
  EXPECT_EQ(names, (std::vector<std::string>{"performance", "sensitivity", "optimisation", "sweep", "reduction",
                                              "calibration", "identification", "campaign_simulation",
                                              "aerofoil_response"}));
  EXPECT_THROW(cyclo::api::operation("teleport"), std::out_of_range);
  const cyclo::api::json body = cyclo::api::parse_json(R"({"operating_point": {"rpm": 600}})");
  const cyclo::api::Answer a = cyclo::api::operation("performance").run(body, {});
  EXPECT_EQ(a.document, cyclo::api::run_performance(body));
  EXPECT_EQ(a.status, cyclo::api::Status::kDone);
  EXPECT_EQ(a.model_evaluations, 1);
  const cyclo::api::json bad = cyclo::api::parse_json(R"({"sensitivity": {"harmonics": [3, 3]}})");
  for (const char* step : {"validate", "run"}) {
    try {
      const auto& op = cyclo::api::operation("sensitivity");
      if (std::string(step) == "validate") op.validate(bad, {});
      else op.run(bad, {});
      FAIL() << step;
    } catch (const cyclo::api::FieldError& e) {
      EXPECT_EQ(e.pointer, "/sensitivity/harmonics/1") << step;
    }
  }
}

}  // namespace
