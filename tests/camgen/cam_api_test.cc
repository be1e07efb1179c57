// The cam operation's documents: invalid fields give their JSON pointer, a failed check is a 422-style
// CamCheckFailed carrying the report, a draft is cut anyway, and `cyclo cam` writes its files.
#include "cyclo/api/cam.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "test_util.h"
#include "threemf_reader.h"

namespace cyclo::api {
namespace {

using camgen::testing::env;
using camgen::testing::run;
using camgen::testing::TempDir;

struct BadCase {
  const char* body;
  const char* code;
  const char* pointer;
};

TEST(CamApi, InvalidFieldsNameTheirPointer) {
  const BadCase cases[] = {
      {R"({"cam": {"bearing_od_mm": -1}})", code::kOutOfRange, "/cam/bearing_od_mm"},
      {R"({"cam": {"bearing_od_mm": "10"}})", code::kWrongType, "/cam/bearing_od_mm"},
      {R"({"cam": {"clearance_mm": 9}})", code::kOutOfRange, "/cam/clearance_mm"},
      {R"({"cam": {"groove_depth_mm": 12}})", code::kOutOfRange, "/cam/groove_depth_mm"},
      {R"({"cam": {"plate_thickness_mm": 0}})", code::kOutOfRange, "/cam/plate_thickness_mm"},
      {R"({"cam": {"outer_diameter_mm": 100, "bore_diameter_mm": 120}})", code::kConflict, "/cam/bore_diameter_mm"},
      {R"({"cam": {"bolts": {"count": 2.5}}})", code::kWrongType, "/cam/bolts/count"},
      {R"({"cam": {"bolts": {"diameter_mm": 0}}})", code::kOutOfRange, "/cam/bolts/diameter_mm"},
      {R"({"cam": {"bolts": {"pitch": 200}}})", code::kUnknownField, "/cam/bolts/pitch"},
      {R"({"cam": {"min_wall_mm": 0}})", code::kOutOfRange, "/cam/min_wall_mm"},
      {R"({"cam": {"chord_tolerance_mm": 0}})", code::kOutOfRange, "/cam/chord_tolerance_mm"},
      {R"({"cam": {"pressure_angle_limit_deg": 90}})", code::kOutOfRange, "/cam/pressure_angle_limit_deg"},
      {R"({"cam": {"draft": "yes"}})", code::kWrongType, "/cam/draft"},
      {R"({"cam": {"colour": "red"}})", code::kUnknownField, "/cam/colour"},
      {R"({"cam": 3})", code::kWrongType, "/cam"},
      {R"({"cams": {}})", code::kUnknownField, "/cams"},
      {R"({"operating_point": {"rpm": -5}})", code::kOutOfRange, "/operating_point/rpm"},
      {R"({"cam": {"allowable_contact_pressure_mpa": -40}})", code::kOutOfRange, "/cam/allowable_contact_pressure_mpa"},
      {R"({"cam": {"allowable_contact_pressure_mpa": 0}})", code::kOutOfRange, "/cam/allowable_contact_pressure_mpa"},
      {R"({"cam": {"bearing_width_mm": 0}})", code::kOutOfRange, "/cam/bearing_width_mm"},
      {R"({"cam": {"bearing_load_rating_n": -1}})", code::kOutOfRange, "/cam/bearing_load_rating_n"},
      {R"({"cam": {"friction_coefficient": -0.1}})", code::kOutOfRange, "/cam/friction_coefficient"},
      {R"({"rotor": {"blade_mass_kg": -0.02}})", code::kOutOfRange, "/rotor/blade_mass_kg"},
      {R"({"rotor": {"pitch_inertia_kg_m2": -1}})", code::kOutOfRange, "/rotor/pitch_inertia_kg_m2"},
  };
  for (const auto& c : cases) {
    try {
      decode_cam_request(parse_json(c.body));
      ADD_FAILURE() << "accepted " << c.body;
    } catch (const FieldError& e) {
      EXPECT_EQ(e.code, c.code) << c.body << ": " << e.what();
      EXPECT_EQ(e.pointer, c.pointer) << c.body << ": " << e.what();
      EXPECT_FALSE(e.expected.empty());
    }
  }
}

TEST(CamApi, DefaultsDecode) {
  const CamRequest r = decode_cam_request(parse_json("{}"));
  EXPECT_EQ(r.cam.bearing_od_mm, 10.0);
  EXPECT_EQ(r.cam.clearance_mm, 0.3);
  EXPECT_EQ(r.cam.groove_depth_mm, 5.0);
  EXPECT_EQ(r.cam.plate_thickness_mm, 10.0);
  EXPECT_EQ(r.cam.min_wall_mm, 1.5);
  EXPECT_EQ(r.cam.chord_tolerance_mm, 0.01);
  EXPECT_EQ(r.cam.pressure_angle_limit_deg, 65.0);
  EXPECT_EQ(r.cam.bolts.count, 6);
  EXPECT_FALSE(r.draft);
}

TEST(CamApi, HhcCamManifest) {
  const auto a = run_cam(parse_json(R"({"operating_point": {"rpm": 600, "pitch": {"amplitude_deg": 40}},
      "hhc": [{"harmonic": 3, "amplitude_deg": 2, "phase_deg": 10}]})"));
  const json& m = a.manifest;
  EXPECT_TRUE(m["passed"].get<bool>());
  EXPECT_EQ(m["inputs"]["request"]["hhc"][0]["harmonic"], 3);
  EXPECT_EQ(m["inputs"]["resolved"]["cam"]["bearing_od_mm"], 10.0);
  EXPECT_GT(m["performance"]["mean"]["thrust_n"].get<double>(), 0.0);
  EXPECT_EQ(m["performance"]["vibration"]["z"].size(), 16u);
  EXPECT_TRUE(m["geometry"]["mesh"]["closed"].get<bool>());
  EXPECT_GT(m["geometry"]["max_departure_mm"].get<double>(), 0.0);
  EXPECT_LT(m["geometry"]["max_departure_mm"].get<double>(), 1.0);
  bool saw_pa = false;
  for (const auto& c : m["checks"]) {
    for (const char* k : {"name", "value", "limit", "margin", "unit", "passed", "severity", "where", "azimuth_deg", "advice"}) {
      EXPECT_TRUE(c.contains(k)) << k;
    }
    if (c["name"] == "pressure_angle") saw_pa = true;
  }
  EXPECT_TRUE(saw_pa);
  EXPECT_FALSE(a.stl.empty());
  EXPECT_NE(a.dxf.find("AC1015"), std::string::npos);
  EXPECT_NE(a.svg.find("<svg"), std::string::npos);
  EXPECT_NE(a.departure_svg.find("<svg"), std::string::npos);
}

TEST(CamApi, ManifestCarriesThePinAndGrooveLoads) {
  const auto a = run_cam(parse_json(R"({"hhc": [{"harmonic": 3, "amplitude_deg": 2, "phase_deg": 10}]})"));
  const json& l = a.manifest["loads"];
  EXPECT_EQ(l["per_azimuth"]["azimuth_deg"].size(), 360u);
  EXPECT_GT(l["peak"]["contact_force_n"].get<double>(), 0.0);
  EXPECT_GT(l["peak"]["contact_pressure_mpa"].get<double>(), 0.0);
  EXPECT_EQ(l["options"]["allowable_contact_pressure_mpa"], 40.0);
  EXPECT_EQ(l["mean_absorbed_power_w"], 0.0);  // frictionless by default
  bool saw = false;
  for (const auto& c : a.manifest["checks"])
    if (c["name"] == "contact_pressure") saw = c["passed"].get<bool>();
  EXPECT_TRUE(saw);
  EXPECT_EQ(a.manifest["files"]["loads_svg"], "loads.svg");
  EXPECT_NE(a.loads_svg.find("<svg"), std::string::npos);
  // The plot drawn again from the manifest alone (what the service serves) is the cut's, byte for byte; a
  // manifest without loads has none. The JSON text round trip is the stored one.
  EXPECT_EQ(loads_svg_from_manifest(parse_json(a.manifest.dump())).value_or(""), a.loads_svg);
  json old = a.manifest;
  old.erase("loads");
  EXPECT_FALSE(loads_svg_from_manifest(old).has_value());
  // With wall changes and an inner wall: a blade whose centre of gravity is ahead of the axis.
  const auto w = run_cam(parse_json(R"({"rotor": {"blade_mass_kg": 0.04, "cg_behind_pitch_axis_m": -0.004,
                                         "pitch_inertia_kg_m2": 1.2e-5}, "cam": {"draft": true}})"));
  EXPECT_EQ(loads_svg_from_manifest(parse_json(w.manifest.dump())).value_or(""), w.loads_svg);
  // A friction coefficient costs power.
  const auto f = run_cam(parse_json(R"({"cam": {"friction_coefficient": 0.1}})"));
  EXPECT_GT(f.manifest["loads"]["mean_absorbed_power_w"].get<double>(), 0.0);
}

TEST(CamApi, ContactPressureAboveTheAllowableFailsWithValueLimitAndAzimuth) {
  const auto ok = run_cam(parse_json("{}"));
  const double p = ok.manifest["loads"]["peak"]["contact_pressure_mpa"].get<double>();
  const double at = ok.manifest["loads"]["peak"]["contact_pressure_azimuth_deg"].get<double>();
  json body = parse_json("{}");
  body["cam"]["allowable_contact_pressure_mpa"] = 0.5 * p;
  try {
    run_cam(body);
    FAIL() << "a cam above its allowable contact pressure was cut";
  } catch (const CamCheckFailed& e) {
    EXPECT_EQ(e.code, code::kInfeasible);
    const auto& failed = e.report["failed"];
    EXPECT_NE(std::find(failed.begin(), failed.end(), "contact_pressure"), failed.end()) << failed.dump();
    bool saw = false;
    for (const auto& c : e.report["checks"]) {
      if (c["name"] != "contact_pressure") continue;
      saw = true;
      EXPECT_FALSE(c["passed"].get<bool>());
      EXPECT_EQ(c["severity"], "error");
      EXPECT_NEAR(c["value"].get<double>(), p, 1e-9 * p);
      EXPECT_NEAR(c["limit"].get<double>(), 0.5 * p, 1e-12 * p);
      EXPECT_NEAR(c["azimuth_deg"].get<double>(), at, 1e-9);
    }
    EXPECT_TRUE(saw);
    // The message a person reads names the value and the limit.
    EXPECT_NE(std::string(e.what()).find("contact_pressure"), std::string::npos) << e.what();
  }
}

constexpr const char* kUndercut =
    R"({"hhc": [{"harmonic": 16, "amplitude_deg": 10}], "cam": {"bearing_od_mm": 30}})";

TEST(CamApi, FailedCheckThrowsWithTheReport) {
  try {
    run_cam(parse_json(kUndercut));
    FAIL() << "an undercutting cam was cut";
  } catch (const CamCheckFailed& e) {
    EXPECT_EQ(e.code, code::kInfeasible);
    EXPECT_EQ(e.pointer, "/cam");
    EXPECT_FALSE(e.report["passed"].get<bool>());
    const auto& failed = e.report["failed"];
    EXPECT_NE(std::find(failed.begin(), failed.end(), "radius_of_curvature"), failed.end()) << failed.dump();
    EXPECT_NE(std::string(e.what()).find("radius_of_curvature"), std::string::npos);
    EXPECT_GT(e.report["checks"].size(), 5u);
  }
}

TEST(CamApi, DraftIsCutAnyway) {
  json body = parse_json(kUndercut);
  body["cam"]["draft"] = true;
  const auto a = run_cam(body);
  EXPECT_FALSE(a.manifest["passed"].get<bool>());
  EXPECT_TRUE(a.manifest["draft"].get<bool>());
  EXPECT_FALSE(a.dxf.empty());
  // Its outlines cross, so there is no mesh: an empty STL (no triangles) and no 3MF.
  EXPECT_EQ(a.manifest["geometry"]["mesh"]["triangles"], 0);
  EXPECT_TRUE(a.threemf.empty());
  // A draft whose solid builds (it only exceeds a pressure-angle limit) has a 3MF that says it is a draft.
  const auto p = run_cam(parse_json(R"({"cam": {"pressure_angle_limit_deg": 30, "draft": true}})"));
  ASSERT_FALSE(p.manifest["passed"].get<bool>());
  const auto r = camgen::testing::read_3mf(p.threemf);
  ASSERT_EQ(r.error, "");
  EXPECT_NE(camgen::testing::meta(r, "Description").find("\nDRAFT: fails manufacturability checks: pressure_angle"),
            std::string::npos)
      << camgen::testing::meta(r, "Description");
}

// The request hash is SHA-256 of the canonical JSON text: known answers from sha256sum (printf '{}' | sha256sum;
// printf '{"a":2,"b":1}' | sha256sum), and member order does not change it.
TEST(CamApi, RequestHashIsTheSha256OfTheCanonicalText) {
  EXPECT_EQ(request_sha256(json::object()), "44136fa355b3678a1146ad16f7e8649e94fb4fc21fe77e8310c060f61caaff8a");
  EXPECT_EQ(request_sha256(parse_json(R"({ "b": 1,  "a": 2 })")),
            "d3626ac30a87e6f7a6428233b3c68299976865fa5508e4267c5415c76af7a772");
  EXPECT_NE(request_sha256(parse_json(R"({"a": 2, "b": 1.5})")), request_sha256(parse_json(R"({"a": 2, "b": 1})")));
}

// run_cam's 3MF: named after the cam, the stamp's id as part number and its time as CreationDate; without a
// stamp the part number is the hash's prefix and the date is now (RFC 3339 UTC).
TEST(CamApi, ThreeMfCarriesTheStampAndTheRequestHash) {
  const json body = parse_json(R"({"hhc": [{"harmonic": 3, "amplitude_deg": 2, "phase_deg": 10}]})");
  const std::string hash = request_sha256(body);
  const auto stamped = run_cam(body, {}, {"01JFCAM0000000000000000000", "2026-12-15T18:30:00.123Z"});
  const auto r = camgen::testing::read_3mf(stamped.threemf);
  ASSERT_EQ(r.error, "");
  EXPECT_EQ(r.part_number, "01JFCAM0000000000000000000");
  EXPECT_EQ(r.name.rfind("cyclo face cam: e = ", 0), 0u) << r.name;
  EXPECT_NE(r.name.find("3/rev 2.00 deg @ 10.0 deg"), std::string::npos) << r.name;
  EXPECT_EQ(camgen::testing::meta(r, "CreationDate"), "2026-12-15T18:30:00.123Z");
  const std::string d = camgen::testing::meta(r, "Description");
  EXPECT_NE(d.find("\nrequest_id=01JFCAM0000000000000000000"), std::string::npos) << d;
  EXPECT_NE(d.find("\nrequest_sha256=" + hash), std::string::npos) << d;
  EXPECT_NE(d.find("\nmaterial=PA12"), std::string::npos) << d;
  EXPECT_EQ(r.triangles.size(), stamped.manifest["geometry"]["mesh"]["triangles"].get<std::size_t>());

  const auto plain = camgen::testing::read_3mf(run_cam(body).threemf);
  ASSERT_EQ(plain.error, "");
  EXPECT_EQ(plain.part_number, "sha256:" + hash.substr(0, 16));
  EXPECT_TRUE(std::regex_match(camgen::testing::meta(plain, "CreationDate"),
                               std::regex(R"(20\d\d-\d\d-\d\dT\d\d:\d\d:\d\dZ)")))
      << camgen::testing::meta(plain, "CreationDate");
  EXPECT_EQ(camgen::testing::meta(plain, "Description").find("request_id="), std::string::npos);
}

TEST(CamApi, CliWritesEveryFile) {
  const std::string bin = env("CYCLO_BIN");
  ASSERT_FALSE(bin.empty()) << "CYCLO_BIN not set";
  TempDir dir;
  const auto req = dir.write("req.json", R"({"hhc": [{"harmonic": 3, "amplitude_deg": 2, "phase_deg": 10}]})");
  const auto out = dir.path() / "out";
  const auto r = run(bin + "/cyclo cam " + req.string() + " --out " + out.string() + " --compact");
  ASSERT_EQ(r.status, 0) << r.out;
  const json printed = parse_json(r.out);
  EXPECT_TRUE(printed["passed"].get<bool>());
  for (const char* f : {"cam.stl", "cam.3mf", "cam.dxf", "preview.svg", "departure.svg", "loads.svg", "manifest.json"}) {
    EXPECT_TRUE(std::filesystem::is_regular_file(out / f)) << f;
    EXPECT_GT(std::filesystem::file_size(out / f), 100u) << f;
  }
  std::ifstream mf(out / "manifest.json");
  const json written = json::parse(mf);
  EXPECT_EQ(written["checks"], printed["checks"]);
  // The 3MF beside the STL is the same part: triangle count and enclosed volume (both from the files' own
  // triangles; the volume to the bound of tests/camgen/threemf_test.cc: area x sqrt 3 x the largest
  // coordinate difference lib3mf's 6-decimal single-precision text allows).
  const auto slurp = [](const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  const auto stl = camgen::testing::read_stl(slurp(out / "cam.stl"));
  const auto three = camgen::testing::read_3mf(slurp(out / "cam.3mf"));
  ASSERT_EQ(three.error, "");
  EXPECT_EQ(three.unit, static_cast<DWORD>(NMR::MODELUNIT_MILLIMETER));
  EXPECT_EQ(three.triangles.size(), stl.size());
  EXPECT_EQ(static_cast<long>(stl.size()), printed["geometry"]["mesh"]["triangles"].get<long>());
  double max_abs = 0;
  for (const auto& t : stl)
    for (const auto& p : t)
      for (double x : p) max_abs = std::max(max_abs, std::abs(x));
  const double tolerance_mm3 = camgen::testing::area(stl) * std::sqrt(3.0) * (1e-6 + 0x1p-23 * max_abs);
  EXPECT_NEAR(camgen::testing::volume(three.triangles), camgen::testing::volume(stl), tolerance_mm3);
  EXPECT_EQ(three.material_name, "PA12");
  EXPECT_NE(camgen::testing::meta(three, "Description").find("request_sha256=" + request_sha256(parse_json(slurp(req)))),
            std::string::npos);

  const auto bad = dir.write("bad.json", kUndercut);
  const auto rb = run(bin + "/cyclo cam " + bad.string() + " --out " + (dir.path() / "bad").string() + " --quiet 2>&1");
  EXPECT_EQ(rb.status, 2) << rb.out;
  EXPECT_NE(rb.out.find("\"infeasible\""), std::string::npos) << rb.out;
  EXPECT_TRUE(std::filesystem::is_regular_file(dir.path() / "bad" / "checks.json"));

  const auto help = run(bin + "/cyclo cam --help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("--out DIR"), std::string::npos);
}

}  // namespace
}  // namespace cyclo::api

namespace cyclo::api {
namespace {

TEST(CamApi, OptimisationRequestCutsItsOptimum) {
  const auto a = run_cam(parse_json(R"({"optimisation": {"harmonics": [3]}, "cam": {"bolts": {"count": 4}}})"));
  const json& m = a.manifest;
  ASSERT_TRUE(m.contains("optimisation"));
  const json& in = m["optimisation"]["inputs"];
  ASSERT_EQ(in.size(), 1u);
  // The cut schedule is the optimum: the manifest's pitch inputs are the optimiser's.
  EXPECT_EQ(m["pitch"]["hhc"][0]["harmonic"], 3);
  EXPECT_DOUBLE_EQ(m["pitch"]["hhc"][0]["sine_deg"].get<double>(), in[0]["sine_deg"].get<double>());
  EXPECT_DOUBLE_EQ(m["pitch"]["hhc"][0]["cosine_deg"].get<double>(), in[0]["cosine_deg"].get<double>());
  EXPECT_TRUE(m["passed"].get<bool>());
}

TEST(CamApi, OptimisationOnTopOfTheRequestsOwnHhcCutsTheSum) {
  // The optimiser keeps the request's own hhc in its baseline and adds its inputs on top; the cam must
  // carry both.
  const auto a = run_cam(parse_json(R"({"hhc": [{"harmonic": 3, "sine_deg": 0.5}, {"harmonic": 5, "cosine_deg": 0.2}],
                                        "optimisation": {"harmonics": [3]}})"));
  const json& m = a.manifest;
  const json& in = m["optimisation"]["inputs"];
  ASSERT_EQ(m["pitch"]["hhc"].size(), 2u);
  EXPECT_EQ(m["pitch"]["hhc"][0]["harmonic"], 3);
  EXPECT_NEAR(m["pitch"]["hhc"][0]["sine_deg"].get<double>(), 0.5 + in[0]["sine_deg"].get<double>(), 1e-12);
  EXPECT_NEAR(m["pitch"]["hhc"][0]["cosine_deg"].get<double>(), in[0]["cosine_deg"].get<double>(), 1e-12);
  EXPECT_EQ(m["pitch"]["hhc"][1]["harmonic"], 5);
  EXPECT_NEAR(m["pitch"]["hhc"][1]["cosine_deg"].get<double>(), 0.2, 1e-12);
}

// A cam's label and notes (issue 11): taken out of the request (so the hash and the cut are the request's without
// them), checked as UTF-8 text of at most 120 / 4000 code points without control characters but newline and tab.
TEST(CamApi, LabelAndNotesAreTakenOutAndChecked) {
  json body = {{"hhc", json::array()}, {"label", "3/Rev 2.15\u00b0 \u2014 rig A"}, {"notes", "line 1\n\tline 2"}};
  const json without = {{"hhc", json::array()}};
  const CamLabel l = take_cam_label(body);
  EXPECT_EQ(body, without);
  EXPECT_EQ(*l.label, "3/Rev 2.15\u00b0 \u2014 rig A");
  EXPECT_EQ(*l.notes, "line 1\n\tline 2");
  EXPECT_EQ(request_sha256(body), request_sha256(without));
  json none = without;
  EXPECT_FALSE(take_cam_label(none).label);

  // 120 code points pass however many bytes they take (a 2-byte and a 4-byte character); 121 do not.
  for (const std::string c : {"a", "\u00e9", "\U0001F600"}) {
    std::string ok;
    for (int i = 0; i < 120; ++i) ok += c;
    json b = {{"label", ok}};
    EXPECT_EQ(*take_cam_label(b).label, ok);
    json over = {{"label", ok + c}};
    try {
      take_cam_label(over);
      ADD_FAILURE() << "121 characters passed";
    } catch (const FieldError& e) {
      EXPECT_EQ(e.pointer, "/label");
      EXPECT_EQ(e.code, code::kInvalidValue);
      EXPECT_EQ(e.got, "121 characters");
    }
  }
  const auto refused = [](json b, const std::string& pointer, const std::string& got_has) {
    try {
      take_cam_label(b);
      ADD_FAILURE() << "accepted " << b.dump(-1, ' ', false, json::error_handler_t::replace);
    } catch (const FieldError& e) {
      EXPECT_EQ(e.pointer, pointer);
      EXPECT_NE(e.got.find(got_has), std::string::npos) << e.got;
    }
  };
  refused({{"label", std::string("a\0b", 3)}}, "/label", "U+0000");
  refused({{"label", "a\x1b[31m"}}, "/label", "U+001B");
  refused({{"label", "a\x7f"}}, "/label", "U+007F");
  refused({{"notes", "a\xc2\x9b"}}, "/notes", "U+009B");  // C1 CSI
  refused({{"notes", "a\rb"}}, "/notes", "U+000D at character 2");
  refused({{"notes", std::string(4001, 'n')}}, "/notes", "4001 characters");
  refused({{"label", "\xc0\xaf"}}, "/label", "not UTF-8 at byte 0");         // overlong '/'
  refused({{"label", "ab\xed\xa0\x80"}}, "/label", "not UTF-8 at byte 2");   // a UTF-16 surrogate
  refused({{"label", "\xe2\x82"}}, "/label", "not UTF-8 at byte 0");         // cut short
  refused({{"label", json::array()}}, "/label", "[]");
  json notes_ok = {{"notes", std::string(4000, 'n')}};
  EXPECT_EQ(take_cam_label(notes_ok).notes->size(), 4000u);

  // An edit: label and/or notes, null clears; nothing else.
  const CamLabel e = decode_cam_label_edit({{"notes", nullptr}});
  EXPECT_FALSE(e.label);
  EXPECT_EQ(*e.notes, "");
  EXPECT_THROW(decode_cam_label_edit(json::object()), FieldError);
  EXPECT_THROW(decode_cam_label_edit({{"label", "x"}, {"hhc", json::array()}}), FieldError);
  EXPECT_THROW(decode_cam_label_edit(json::array()), FieldError);
}

// `cyclo cam` takes the same members and writes them into manifest.json (and the printed manifest); the files are
// those of the request without them.
TEST(CamApi, CliWritesTheLabelIntoTheManifest) {
  const std::string bin = env("CYCLO_BIN");
  ASSERT_FALSE(bin.empty()) << "CYCLO_BIN not set";
  TempDir dir;
  const auto req = dir.write("req.json", R"({"label": "rig A", "notes": "first\nsecond", "cam": {"chord_tolerance_mm": 0.05}})");
  const auto out = dir.path() / "out";
  const auto r = run(bin + "/cyclo cam " + req.string() + " --out " + out.string() + " --compact");
  ASSERT_EQ(r.status, 0) << r.out;
  std::ifstream mf(out / "manifest.json");
  const json written = json::parse(mf);
  EXPECT_EQ(written["label"], "rig A");
  EXPECT_EQ(written["notes"], "first\nsecond");
  EXPECT_EQ(parse_json(r.out)["label"], "rig A");
  EXPECT_FALSE(written["inputs"]["request"].contains("label"));
  const auto bad = dir.write("bad.json", R"({"label": "a\u0007"})");
  const auto rb = run(bin + "/cyclo cam " + bad.string() + " --out " + (dir.path() / "bad").string() + " 2>&1");
  EXPECT_EQ(rb.status, 2) << rb.out;
  EXPECT_NE(rb.out.find("/label"), std::string::npos) << rb.out;
}

}  // namespace
}  // namespace cyclo::api
