// The `pavetwin` command: help, version, exit codes, and that stages not built yet refuse to run.
#include <array>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <cstdio>
#include <string>
#include <sys/wait.h>

#include <catch2/catch.hpp>

using Catch::Matchers::Contains;

namespace {
struct Result {
  int code;
  std::string output;
};
Result run_in_env(const std::string& env, const std::string& args) {
  const std::string cmd = (env.empty() ? "" : "env " + env + " ") + std::string(PAVETWIN_EXE) + " " + args + " 2>&1";
  std::FILE* p = ::popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  std::string out;
  std::array<char, 4096> buf{};
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int status = ::pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}
Result run(const std::string& args) { return run_in_env("", args); }
}  // namespace

TEST_CASE("cli: --version and --help", "[cli]") {
  const auto v = run("--version");
  CHECK(v.code == 0);
  CHECK_THAT(v.output, Contains("pavetwin 0."));
  const auto h = run("--help");
  CHECK(h.code == 0);
  for (const char* sub : {"segment", "grains", "reconstruct", "generate", "simulate", "compare", "report", "run", "phantom", "tables"}) {
    CHECK_THAT(h.output, Contains(sub));
  }
}

TEST_CASE("cli: every subcommand has --help", "[cli]") {
  for (const char* sub : {"segment", "grains", "reconstruct", "generate", "simulate", "compare", "report", "run", "phantom",
                          "tables", "fit-burgers", "voids"}) {
    const auto r = run(std::string(sub) + " --help");
    INFO(sub << ": " << r.output);
    CHECK(r.code == 0);
    CHECK_THAT(r.output, Contains(sub));
  }
}

TEST_CASE("cli: reconstruct writes templates and quality per method and budget, and refuses bad input", "[cli][reconstruct]") {
  const std::string out = "/tmp/pavetwin_test_cli_reconstruct";
  std::filesystem::remove_all(out);
  const auto r = run("-q reconstruct --shape dumbbell --size \"8 mm\" --spheres 5,20 --method all --voxels-across 40 --out " + out);
  INFO(r.output);
  REQUIRE(r.code == 0);
  std::ifstream f(out + "/quality.csv");
  std::string line;
  int rows = -1;
  while (std::getline(f, line)) ++rows;
  CHECK(rows == 6);
  CHECK(std::filesystem::exists(out + "/templates/medial_20.json"));
  CHECK(std::filesystem::exists(out + "/surface.vtp"));
  const auto none = run("reconstruct");
  CHECK(none.code == 1);
  CHECK_THAT(none.output, Contains("needs one input"));
  const auto shape = run("reconstruct --shape blob");
  CHECK(shape.code == 1);
  CHECK_THAT(shape.output, Contains("unknown shape"));
  const auto budget = run("reconstruct --shape cube --spheres 20,x");
  CHECK(budget.code == 1);
  CHECK_THAT(budget.output, Contains("--spheres"));
  const auto lib = run("reconstruct labels.vti --spheres 10,20");
  CHECK(lib.code == 1);
  CHECK_THAT(lib.output, Contains("one --spheres count"));
}

// A closed box [0, a] x [0, b] x [0, c] as OFF, 12 outward triangles.
void write_box_off(const std::string& file, double a, double b, double c) {
  std::ofstream f(file);
  f << "OFF\n8 12 0\n";
  for (int i = 0; i < 8; ++i) f << (i & 1 ? a : 0) << " " << (i & 2 ? b : 0) << " " << (i & 4 ? c : 0) << "\n";
  const int tri[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4}, {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& t : tri) f << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
}

TEST_CASE("cli: reconstruct reads a mesh's unit, warns at implausible sizes, and says which resolution a needle needs", "[cli][reconstruct]") {
  const std::string box = "/tmp/pavetwin_test_cli_box_mm.off";
  write_box_off(box, 12, 10, 8);  // a 12 x 10 x 8 mm grain, in millimetres
  const std::string out = "/tmp/pavetwin_test_cli_units";
  const auto metres = run("reconstruct " + box + " --spheres 5 --voxels-across 30 --no-surfaces --out " + out);
  INFO(metres.output);
  CHECK(metres.code == 0);
  CHECK_THAT(metres.output, Contains("implausible for aggregate") && Contains("--mesh-units"));
  const auto mm = run("reconstruct " + box + " --mesh-units mm --spheres 5 --voxels-across 30 --no-surfaces --out " + out);
  INFO(mm.output);
  CHECK(mm.code == 0);
  CHECK_THAT(mm.output, !Contains("implausible"));
  const std::string needle = "/tmp/pavetwin_test_cli_needle.off";
  write_box_off(needle, 40, 0.2, 0.2);  // 40 mm long, 0.2 mm thick
  const auto thin = run("reconstruct " + needle + " --mesh-units mm --spheres 5 --no-surfaces --out " + out);
  INFO(thin.output);
  CHECK(thin.code == 1);
  CHECK_THAT(thin.output, Contains("no voxel centre lies inside") && Contains("use --voxels-across"));
  // The resolution it names works.
  const auto at = thin.output.find("use --voxels-across ");
  REQUIRE(at != std::string::npos);
  const int needed = std::stoi(thin.output.substr(at + 20));
  const auto fine = run("reconstruct " + needle + " --mesh-units mm --spheres 5 --no-surfaces --voxels-across " + std::to_string(needed) +
                        " --out " + out);
  INFO(fine.output);
  CHECK(fine.code == 0);
}

TEST_CASE("cli: bad options and missing subcommand exit 1", "[cli]") {
  CHECK(run("--no-such-option").code == 1);
  CHECK(run("").code == 1);
  const auto r = run("tables --data /nonexistent");
  CHECK(r.code == 1);
  CHECK_THAT(r.output, Contains("/nonexistent"));
}

#ifndef PAVETWIN_EXE_HAS_MPI
TEST_CASE("cli: simulate started as several MPI ranks without MPI refuses, instead of N copies writing the same files", "[cli]") {
  const std::string scene = std::string(PAVETWIN_TEST_DATA_DIR) + "/scenes/drop_box.yaml";
  const auto r = run_in_env("OMPI_COMM_WORLD_SIZE=2", "simulate " + scene + " --out " + (std::filesystem::temp_directory_path() / "pavetwin_cli_mpi").string());
  CHECK(r.code == 1);
  CHECK_THAT(r.output, Contains("one of 2 MPI ranks") && Contains("-DPAVETWIN_MPI=ON"));
}
#endif

TEST_CASE("cli: tables writes the derived sizes", "[cli]") {
  const std::string out = "/tmp/pavetwin_test_cli_tables";
  const auto r = run("-q tables --out " + out);
  INFO(r.output);
  CHECK(r.code == 0);
  CHECK_THAT(r.output, Contains("1.0957"));
  std::FILE* f = std::fopen((out + "/table5_band_sizes.csv").c_str(), "r");
  CHECK(f != nullptr);
  if (f) std::fclose(f);
}

TEST_CASE("cli: generate --mix derives a user's mixture's sample, and names a bad file's key", "[cli][mix]") {
  const std::string out = "/tmp/pavetwin_test_cli_mix";
  const auto r = run("generate --mix " + std::string(PAVETWIN_TEST_DATA_DIR) + "/mixes/paper_pa.yaml --out " + out);
  INFO(r.output);
  CHECK(r.code == 0);
  CHECK_THAT(r.output, Contains("porous asphalt") && Contains("air void 25.0 %"));
  std::FILE* f = std::fopen((out + "/report.json").c_str(), "r");
  CHECK(f != nullptr);
  if (f) std::fclose(f);
  const std::string bad = "/tmp/pavetwin_test_cli_mix_bad.yaml";
  if (std::FILE* w = std::fopen(bad.c_str(), "w")) {
    std::fputs("format: pavetwin-mix/1\ngradation: [{sieve: 16 mm, passing: 100 %}, {sieve: 8 mm, passing: 50 %}]\n"
               "aggregate_density: 2650 kg/m^3\nbinder: {content: 5 %, density: 1030}\nparticles_from: 8 mm\n"
               "specimen: {mould_diameter: 100 mm, mass: 1 kg}\n", w);
    std::fclose(w);
  }
  const auto e = run("generate --mix " + bad);
  CHECK(e.code == 1);
  CHECK_THAT(e.output, Contains("binder.density") && Contains("kg/m^3"));
}

TEST_CASE("cli: fit-burgers on the bundled synthetic DSR curves prints Table 2", "[cli]") {
  const std::string out = "/tmp/pavetwin_test_cli_fit";
  const auto r = run(std::string("-q fit-burgers ") + PAVETWIN_TEST_DATA_DIR + "/dsr/synthetic_table2.csv --out " + out);
  INFO(r.output);
  CHECK(r.code == 0);
  CHECK_THAT(r.output, Contains("15.12") && Contains("530.1") && Contains("10.52") && Contains("2.05"));
  CHECK_THAT(r.output, Contains("40.27") && Contains("613.5"));
  CHECK(run("-q fit-burgers /nonexistent.csv").code == 1);
}

TEST_CASE("cli: Ctrl-C stops simulate with a checkpoint, and --resume finishes the run", "[cli]") {
  const std::string out = "/tmp/pavetwin_test_cli_sigint";
  std::filesystem::remove_all(out);
  const std::string scene = std::string(PAVETWIN_TEST_DATA_DIR) + "/scenes/drop_box.yaml";
  // Start the run in the background, interrupt it after a moment, and collect its exit code.
  const std::string cmd = std::string(PAVETWIN_EXE) + " -q simulate " + scene + " --out " + out + " & pid=$!; sleep 2; kill -INT $pid; wait $pid; echo \"rc=$?\"";
  std::FILE* p = ::popen(("bash -c '" + cmd + "' 2>&1").c_str(), "r");
  REQUIRE(p != nullptr);
  std::string text;
  std::array<char, 4096> buf{};
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) text.append(buf.data(), n);
  ::pclose(p);
  INFO(text);
  CHECK_THAT(text, Contains("rc=130") && Contains("--resume"));
  CHECK(std::filesystem::exists(out + "/checkpoint.bin"));
  const auto r = run("-q simulate " + scene + " --out " + out + " --resume");
  CHECK(r.code == 0);
}

TEST_CASE("cli: a checkpoint of another time step is refused, or continued at the new one with --new-time-step", "[cli]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "pavetwin_new_step";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string scene = (fs::path(PAVETWIN_TEST_FIXTURES_DIR) / "tiny_gyratory.yaml").string();
  const std::string out = (dir / "run").string();
  REQUIRE(run("-q simulate " + scene + " --out " + out + " --threads 1 --max-steps 3000").code == 0);
  REQUIRE(fs::exists(out + "/checkpoint.bin"));
  // The same scene at a smaller step (what a blow-up's message advises).
  std::ifstream in(scene);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string from = "time: {step_fraction: 0.2}";
  REQUIRE(text.find(from) != std::string::npos);
  text.replace(text.find(from), from.size(), "time: {step_fraction: 0.1}");
  const std::string smaller = (dir / "smaller.yaml").string();
  std::ofstream(smaller) << text;
  const auto refused = run("simulate " + smaller + " --out " + out + " --threads 1 --resume --max-steps 100");
  CHECK(refused.code == 1);
  CHECK_THAT(refused.output, Contains("checkpoint.bin") && Contains("--resume --new-time-step"));
  const auto continued = run("simulate " + smaller + " --out " + out + " --threads 1 --resume --new-time-step --max-steps 100");
  INFO(continued.output);
  CHECK(continued.code == 0);
  CHECK_THAT(continued.output, Contains("continuing at the scene's") && Contains("resumed from"));
  // The flag only means something with --resume.
  CHECK(run("-q simulate " + smaller + " --out " + out + " --new-time-step").code != 0);
}

TEST_CASE("cli: the pipeline runs a project to its report, and a rerun skips finished stages", "[cli][pipeline]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "pavetwin_pipeline";
  fs::remove_all(dir);
  fs::create_directories(dir);
  // A tiny gyratory scene (tests/fixtures/tiny_gyratory.yaml): 60 spheres in a 40 mm mould, 3 gyrations.
  {
    fs::copy_file(fs::path(PAVETWIN_TEST_FIXTURES_DIR) / "tiny_gyratory.yaml", dir / "tiny.yaml", fs::copy_options::overwrite_existing);
    std::FILE* f = std::fopen((dir / "project.yaml").c_str(), "w");
    std::fprintf(f, "name: tiny_project\noutput: %s\nscan:\n  phantom: {size: [80, 80, 40], voxel: 0.5 mm, seed: 3, count: 40}\n"
                    "reconstruct: {spheres: 5, max_grains: 4}\n"
                    "simulate: {scene: tiny.yaml}\ncompare: {bins: 10, voxel: 0.5 mm, lab_curve: lab_curve.csv}\n", (dir / "out").c_str());
    std::fclose(f);
    f = std::fopen((dir / "lab_curve.csv").c_str(), "w");
    std::fputs("gyration,height [mm]\n1,30.0\n2,29.5\n3,29.2\n", f);
    std::fclose(f);
  }
  const auto r = run("-q run " + (dir / "project.yaml").string());
  INFO(r.output);
  REQUIRE(r.code == 0);
  const fs::path out = dir / "out";
  for (const char* f : {"report.html", "report.json", "compare/metrics.json", "compare/profiles.csv", "segment/profile.csv",
                        "grains/grains.csv", "grains/labels.vti", "reconstruct/library.json", "reconstruct/library.csv", "simulate/gyrations.csv",
                        "simulate/particles_final.csv"}) {
    CHECK(fs::exists(out / f));
  }
  std::FILE* h = std::fopen((out / "report.html").c_str(), "r");
  std::string html;
  for (int c; (c = std::fgetc(h)) != EOF;) html.push_back(static_cast<char>(c));
  std::fclose(h);
  std::size_t svgs = 0;
  for (auto p = html.find("<svg"); p != std::string::npos; p = html.find("<svg", p + 1)) ++svgs;
  CHECK(svgs == 5);  // profiles, radial rings, height and air void against gyrations, the sphere budget's cost
  CHECK(html.find("Grains as sphere clusters") != std::string::npos);
  CHECK(html.find(">lab</text>") != std::string::npos);  // the lab compaction curve's legend
  CHECK(html.find("data:image/png;base64,") != std::string::npos);
  // The speed-ups' cost against unscaled physics, from bench/results/tradeoff_*_unscaled.csv.
  CHECK(html.find("What the speed-ups cost") != std::string::npos);
  CHECK(html.find("unscaled: ") != std::string::npos);
  CHECK(html.find("all together") != std::string::npos);
  // A rerun after the report was lost: finished stages are skipped, the report comes back.
  fs::remove(out / "report.html");
  const auto again = run("run " + (dir / "project.yaml").string());
  CHECK(again.code == 0);
  CHECK_THAT(again.output, Contains("done already"));
  CHECK(fs::exists(out / "report.html"));
  // A scan without rings (its radial profile empty, as a specimen that is not a cylindrical core
  // gives): compare leaves the radial comparison out and says so, instead of failing.
  const fs::path ringless = dir / "ringless_segment";
  fs::copy(out / "segment", ringless, fs::copy_options::recursive);
  {
    std::FILE* rp = std::fopen((ringless / "radial_profile.csv").c_str(), "w");
    std::fputs("ring,r_from,r_to,void [%]\n", rp);
    std::fclose(rp);
  }
  const auto cmp = run("compare --lab " + ringless.string() + " --sim " + (out / "simulate").string() + " --bins 10 --out " +
                       (dir / "ringless_compare").string());
  INFO(cmp.output);
  CHECK(cmp.code == 0);
  CHECK_THAT(cmp.output, Contains("no rings") && Contains("radial_profile.csv"));
  CHECK(fs::exists(dir / "ringless_compare" / "metrics.json"));
  CHECK_FALSE(fs::exists(dir / "ringless_compare" / "radial.csv"));
  // A roller run (tests/fixtures/tiny_roller.yaml: a pour and one pass) has no sample for compare; its
  // report stands beside the scan: the passes, the tracked particle, the sectors, and the mat's
  // profile after each pass with the scan's over their normalised heights.
  const auto roll = run("-q simulate " + (fs::path(PAVETWIN_TEST_FIXTURES_DIR) / "tiny_roller.yaml").string() + " --out " +
                        (dir / "roller").string() + " --threads 1");
  INFO(roll.output);
  REQUIRE(roll.code == 0);
  const auto roller_report = run("-q report --lab " + (out / "segment").string() + " --sim " + (dir / "roller").string() + " --out " +
                                 (dir / "roller.html").string());
  INFO(roller_report.output);
  REQUIRE(roller_report.code == 0);
  std::FILE* rh = std::fopen((dir / "roller.html").c_str(), "r");
  std::string roller_html;
  for (int c; (c = std::fgetc(rh)) != EOF;) roller_html.push_back(static_cast<char>(c));
  std::fclose(rh);
  CHECK_THAT(roller_html, Contains("Roller passes") && Contains("after pass 1") && Contains("lab (CT)") && Contains("tracked particle") &&
                              Contains("CL") && Contains("27.9 %") && Contains("What the speed-ups cost") &&
                              Contains("speedup.stiffness_scale") && Contains("speedup.fines_mass_scale") && Contains("below the mat's surface") &&
                              Contains("Under the drum"));
  CHECK(roller_html.find("<svg") != std::string::npos);
  // A gyratory run still needs its comparison.
  CHECK(run("report --lab " + (out / "segment").string() + " --sim " + (out / "simulate").string()).code != 0);
  // A bad project names the key.
  std::FILE* b = std::fopen((dir / "bad.yaml").c_str(), "w");
  std::fputs("name: bad\nscan: {stack: nowhere, phantom: {size: [8, 8, 8]}}\nsimulate: {scene: tiny.yaml}\ncompare: {}\n", b);
  std::fclose(b);
  const auto bad = run("run " + (dir / "bad.yaml").string());
  CHECK(bad.code == 1);
  CHECK_THAT(bad.output, Contains("scan.stack") && Contains("exactly one"));
}

TEST_CASE("cli: tradeoff runs a scene per value and reports the error against the first", "[cli][tradeoff]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "pavetwin_tradeoff";
  fs::remove_all(dir);
  const std::string scene = (fs::path(PAVETWIN_TEST_FIXTURES_DIR) / "tiny_gyratory.yaml").string();
  const auto r = run("-q tradeoff " + scene + " --vary speedup.time_compression=50,200 --out " + dir.string());
  INFO(r.output);
  REQUIRE(r.code == 0);
  CHECK(fs::exists(dir / "tradeoff.svg"));
  CHECK(fs::exists(dir / "tradeoff.json"));
  CHECK_THAT(r.output, Contains("50,") && Contains("200,"));
  // The reference's own errors are zero: its row ends ",<height>,0,<void>,0,3,0".
  CHECK_THAT(r.output, Contains(",0,3,0\n"));
  // A rerun finds each run's outcome.json and runs nothing again (a tradeoff stopped midway resumes).
  const auto again = run("tradeoff " + scene + " --vary speedup.time_compression=50,200 --out " + dir.string());
  CHECK(again.code == 0);
  CHECK_THAT(again.output, Contains("done already") && Contains(",0,3,0\n"));
  CHECK(run("tradeoff " + scene + " --vary speedup.time_compression").code == 1);
  // An explicit reference run: its settings named in the CSV's comment, every value's error against it.
  const auto ref = run("-q tradeoff " + scene + " --vary speedup.time_compression=50,200 --reference speedup.time_compression=25 --out " +
                       (dir / "ref").string());
  INFO(ref.output);
  REQUIRE(ref.code == 0);
  CHECK_THAT(ref.output, Contains("# reference: a run with speedup.time_compression=25"));
  CHECK_THAT(ref.output, !Contains(",0,3,0\n"));  // the first value is no longer its own reference
  // A ladder extrapolated to the knob's limit: the line's value there and its standard error.
  const auto ex = run("-q tradeoff " + scene + " --vary speedup.time_compression=50,100,200 --extrapolate-to 1 --out " + (dir / "ex").string());
  INFO(ex.output);
  REQUIRE(ex.code == 0);
  CHECK_THAT(ex.output, Contains("# reference: speedup.time_compression = 1 by a straight line through the 3 values"));
  std::ifstream ej((dir / "ex" / "tradeoff.json").string());
  const std::string ejs((std::istreambuf_iterator<char>(ej)), std::istreambuf_iterator<char>());
  CHECK_THAT(ejs, Contains("\"kind\": \"extrapolated\"") && Contains("standard_error"));
  CHECK(run("tradeoff " + scene + " --vary speedup.time_compression=50,200 --extrapolate-to 1").code == 1);  // two values: no uncertainty
  // A line in another variable (here the compression squared) is named; an unknown form is refused before any run.
  const auto sq = run("-q tradeoff " + scene + " --vary speedup.time_compression=50,100,200 --extrapolate-to 1 --extrapolate-in x^2 --out " +
                      (dir / "sq").string());
  INFO(sq.output);
  CHECK_THAT(sq.output, Contains("by a straight line in x^2 through the 3 values"));
  const auto badform = run("tradeoff " + scene + " --vary speedup.time_compression=50,100,200 --extrapolate-to 1 --extrapolate-in z");
  CHECK(badform.code == 1);
  CHECK_THAT(badform.output, Contains("log(x)") && !Contains("tradeoff: "));
  CHECK_THAT(run("tradeoff " + scene + " --vary speedup.time_compression=50,100,200 --reference speedup.time_compression").output,
             Contains("KEY=VALUE"));
  // Named cases against the scene as written: each setting alone and together.
  const auto cases = run("-q tradeoff " + scene + " --cases \"fast:speedup.time_compression=200;both:speedup.time_compression=200,"
                         "time.step_fraction=0.3\" --out " + (dir / "cases").string());
  INFO(cases.output);
  REQUIRE(cases.code == 0);
  CHECK_THAT(cases.output, Contains("# reference: the scene as written") && Contains("\ncase,wall_time") && Contains("\nfast,") &&
                               Contains("\nboth,") && Contains("\nas written,"));
  CHECK_THAT(cases.output, Contains(",0,3,0\n"));  // the scene as written is its own reference
  CHECK(fs::exists(dir / "cases" / "case_as_written" / "particles_final.csv"));
  CHECK_THAT(run("tradeoff " + scene + " --cases \"fast=speedup.time_compression=200\"").output, Contains("NAME:KEY=V"));
  CHECK_THAT(run("tradeoff " + scene + " --vary speedup.time_compression=50,200 --cases \"a:speedup.time_compression=1\"").output,
             Contains("one of them"));
  CHECK_THAT(run("tradeoff " + scene + " --cases \"a:speedup.time_compression=100\" --extrapolate-to 1").output, Contains("not --cases"));
  const auto bad = run("tradeoff " + scene + " --vary stages.9.gyrate.gyrations=1,2 --out " + dir.string());
  CHECK(bad.code == 1);
  CHECK_THAT(bad.output, Contains("not an item"));
}

TEST_CASE("cli: tradeoff over seeds reports each outcome's spread, and a scene without a device its packing", "[cli][tradeoff]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "pavetwin_tradeoff_seeds";
  fs::remove_all(dir);
  const std::string scene = (fs::path(PAVETWIN_TEST_FIXTURES_DIR) / "tiny_pour.yaml").string();
  const auto r = run("-q tradeoff " + scene + " --vary time.step_fraction=0.1,0.3 --seeds 2 --out " + dir.string());
  INFO(r.output);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.output, Contains("mean particle height [mm]") && Contains("spread: mean particle height [mm]"));
  CHECK(fs::exists(dir / "time.step_fraction_0.3_seed2" / "particles_final.csv"));
  // Two packings of other seeds come to rest at other heights: the spread is not zero.
  std::ifstream f(dir / "tradeoff.csv");
  std::string header, reference;
  std::getline(f, header);
  std::getline(f, reference);
  CHECK(reference.substr(reference.rfind(',') + 1) != "0");
  CHECK(run("tradeoff " + scene + " --vary time.step_fraction=0.1,0.3 --seeds 0").code == 1);
}

TEST_CASE("cli: a report of the scan alone lists the profile per method, the band and the drift found", "[cli][imaging]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "pavetwin_scan_report";
  fs::remove_all(dir);
  const std::string stack = (fs::path(PAVETWIN_TEST_DATA_DIR) / "ct" / "soil_xct_10").string();
  const auto seg = run("-q segment " + stack + " --voxel \"0.1 mm\" --core none --drift vertical --uncertainty --last 3 --out " + (dir / "seg").string());
  INFO(seg.output);
  REQUIRE(seg.code == 0);
  CHECK(fs::exists(dir / "seg" / "variants.csv"));
  CHECK(fs::exists(dir / "seg" / "variant_profiles.csv"));
  const auto rep = run("-q report --lab " + (dir / "seg").string() + " --out " + (dir / "scan.html").string());
  INFO(rep.output);
  REQUIRE(rep.code == 0);
  std::ifstream f(dir / "scan.html");
  const std::string html((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  CHECK_THAT(html, Contains("Air-void profile for each method") && Contains("otsu2_inset") && Contains("otsu3_inset") &&
                       Contains("Intensity drift found") && Contains("The band (shaded) spans"));
  CHECK_THAT(html, Contains("what chose each threshold") && Contains("outer air (envelope auto)") && Contains("in every bin (checked)") &&
                       Contains("Class medians per slice"));
  const auto half = run("report --lab " + (dir / "seg").string() + " --sim somewhere");
  CHECK(half.code == 1);
  CHECK_THAT(half.output, Contains("--sim and --compare together"));
}

TEST_CASE("cli: grains without a voxel size counts voxels, states its seed depth, and labels components or a binary mask", "[cli][imaging]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "pavetwin_cli_grains";
  fs::remove_all(dir);
  const auto ph = run("-q phantom --size 60 60 20 --voxel \"0.5 mm\" --count 25 --min-diameter 3 --max-diameter 5 --out " + (dir / "ph").string());
  REQUIRE(ph.code == 0);
  auto grains = [&](const std::string& extra, const std::string& out) {
    const auto r = run("-q grains " + (dir / "ph").string() + " --glob \"slice_*.tif\" --core circle --core-circle 30 30 27 --envelope off " + extra +
                       " --out " + (dir / out).string());
    INFO(r.output);
    REQUIRE(r.code == 0);
    std::ifstream f(dir / out / "grains.csv");
    return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  };
  const std::string plain = grains("--seed-depth 2", "g");
  CHECK_THAT(plain, Contains("seed depth h = 2 voxels") && Contains("equivalent_diameter_px"));
  CHECK_FALSE(fs::exists(dir / "g" / "gradation.csv"));
  const std::string mm = grains("--voxel \"0.5 mm\"", "gmm");
  CHECK_THAT(mm, Contains("volume [mm^3]") && Contains("h = 1 voxels"));
  CHECK(fs::exists(dir / "gmm" / "gradation.csv"));
  const std::string comp = grains("--components", "gc");
  CHECK_THAT(comp, Contains("connected components"));
  // A binary mask in (the aggregate cores of the phantom's spheres, written by the segmentation of
  // the same stack would be circular: here a mask of two cubes), nonzero = aggregate.
  std::string raw(static_cast<std::size_t>(20 * 20 * 10), '\0');
  for (int z = 2; z < 8; ++z)
    for (int y = 2; y < 8; ++y)
      for (int x = 2; x < 8; ++x) {
        raw[static_cast<std::size_t>((z * 20 + y) * 20 + x)] = 1;
        raw[static_cast<std::size_t>((z * 20 + y + 10) * 20 + x + 10)] = 1;
      }
  fs::create_directories(dir / "mask");
  std::ofstream(dir / "mask" / "m.raw", std::ios::binary) << raw;
  std::ofstream(dir / "mask" / "m.mhd") << "NDims = 3\nDimSize = 20 20 10\nElementType = MET_UCHAR\nElementDataFile = m.raw\n";
  const auto b = run("-q grains " + (dir / "mask" / "m.mhd").string() + " --binary --core none --no-trim --out " + (dir / "gb").string());
  INFO(b.output);
  REQUIRE(b.code == 0);
  std::ifstream f(dir / "gb" / "grains.json");
  const std::string js((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  CHECK_THAT(js, Contains("\"grains\": 2") && Contains("binary mask"));
}

TEST_CASE("cli: voids measures a snapshot in a box, whole and below its surface, and names bad input", "[cli]") {
  // Two layers of a simple cubic lattice of 5 mm spheres (4 x 4 each) in a box 30 mm high: 65.09 %
  // air in the box (1 - pi / 9), 27.27 % below the lattice's surface (1 - 8 / 11; see test_compaction).
  const std::string dir = "/tmp/pavetwin_test_cli_voids";
  std::filesystem::create_directories(dir);
  {
    std::ofstream f(dir + "/lattice.csv");
    f << "id,x [mm],y [mm],z [mm],radius [mm]\n";
    for (int k = 0, n = 0; k < 2; ++k) {
      for (int j = 0; j < 4; ++j) {
        for (int i = 0; i < 4; ++i) f << n++ << "," << -15 + 10 * i << "," << -15 + 10 * j << "," << 5 + 10 * k << ",5\n";
      }
    }
  }
  const std::string box = " --min \"-20 mm, -20 mm, 0 mm\" --max \"20 mm, 20 mm, 30 mm\" --voxel \"0.125 mm\"";
  const auto r = run("-q voids " + dir + "/lattice.csv" + box + " --slices 3 --sectors left,right --out " + dir + "/cells.csv");
  INFO(r.output);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.output, Contains("65.09"));
  CHECK_THAT(r.output, Contains("27.2"));
  std::ifstream cells(dir + "/cells.csv");
  const std::string table((std::istreambuf_iterator<char>(cells)), std::istreambuf_iterator<char>());
  CHECK_THAT(table, Contains("3,20.00,30.00,right,100.000,\n"));  // above the lattice: no region below the surface
  const auto two = run("-q voids " + dir + "/lattice.csv --min \"0 mm, 0 mm\" --max \"1 mm, 1 mm, 1 mm\"");
  CHECK(two.code == 1);
  CHECK_THAT(two.output, Contains("--min"));
  std::ofstream(dir + "/no_radius.csv") << "x [m],y [m],z [m]\n0,0,0\n";
  const auto bad = run("-q voids " + dir + "/no_radius.csv" + box);
  CHECK(bad.code == 1);
  CHECK_THAT(bad.output, Contains("radius"));
}
