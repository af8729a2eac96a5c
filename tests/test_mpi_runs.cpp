// `pavetwin simulate` decomposed (dem/domain_engine.h): run_scene on every rank of the world against
// the same scene on one process, and checkpoints across rank counts. The [slow] cases compare the
// bundled small gyratory and roller with the spread over seeds (ctest label slow).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <mpi.h>

#include "common/atomic_file.h"
#include "common/config.h"
#include "common/paper_tables.h"
#include "dem/domain_engine.h"
#include "dem/scene.h"
#include "dem/simulation.h"
#include "mpi_world.h"
#include "temp_dir.h"

using namespace pavetwin;
using namespace pavetwin::dem;

namespace {

using test::world_rank;
using test::world_size;

// A folder for this world size's run `name`, emptied by rank 0 (every rank then sees it empty).
std::filesystem::path shared_dir(const std::string& name) {
  const std::string full = fmt::format("mpi_{}_{}ranks", name, world_size());
  std::filesystem::path d = std::filesystem::temp_directory_path() / ("pavetwin_" + full);
  if (world_rank() == 0) test::fresh_dir(full);
  MPI_Barrier(MPI_COMM_WORLD);
  return d;
}

// Runs `text` into `folder`: decomposed over the world, or on this process alone.
RunSummary run(const std::string& text, const std::filesystem::path& folder, bool decomposed, long long max_steps = 0,
               bool resume = false) {
  const auto doc = config::Document::parse(text, (paper::data_dir() / "scenes" / "scene.yaml").string());
  const Scene scene = read_scene(doc);
  RunOptions ro;
  ro.progress = false;
  ro.output_folder = folder;
  ro.max_steps = max_steps;
  ro.resume = resume;
  if (decomposed) ro.engine = [](const Scene& sc) { return make_domain_engine(MPI_COMM_WORLD, sc); };
  return run_scene(scene, doc, ro);
}

std::string tiny_gyratory() { return read_file(std::filesystem::path(PAVETWIN_TEST_FIXTURES_DIR) / "tiny_gyratory.yaml"); }

double largest_height_difference(const std::vector<GyrationRow>& a, const std::vector<GyrationRow>& b) {
  double worst = 0.0;
  for (std::size_t g = 0; g < std::min(a.size(), b.size()); ++g) worst = std::max(worst, std::abs(a[g].height_m - b[g].height_m));
  return worst;
}

}  // namespace

TEST_CASE("mpi run: the tiny gyratory decomposed gyrates as on one process, and rank 0 writes the outputs", "[mpi]") {
  const auto world = shared_dir("tiny_world");
  const auto one = test::fresh_dir(fmt::format("mpi_tiny_one_{}of{}", world_rank(), world_size()));
  const RunSummary d = run(tiny_gyratory(), world, true);
  const RunSummary s = run(tiny_gyratory(), one, false);
  REQUIRE(d.gyrations.size() == 3);
  REQUIRE(s.gyrations.size() == 3);
  const double worst = largest_height_difference(d.gyrations, s.gyrations);
  INFO("largest height difference over 3 gyrations: " << worst * 1e3 << " mm (heights " << d.gyrations[2].height_m * 1e3 << " and "
                                                       << s.gyrations[2].height_m * 1e3 << " mm)");
  // The ranks add a particle's forces in another order, so the runs part at rounding and grow apart
  // as packings do; over 3 gyrations that stays far below a sphere's size (6-8 mm) and the seed spread.
  CHECK(worst < 0.05e-3);
  CHECK(std::abs(d.gyrations[2].air_void - s.gyrations[2].air_void) < 0.005);
  CHECK(d.particles == 60);
  MPI_Barrier(MPI_COMM_WORLD);
  if (world_rank() == 0) {
    // One table, one history, one final packing with every particle once.
    CHECK(read_file(world / "gyrations.csv").find("\n3,") != std::string::npos);
    std::string packing = read_file(world / "particles_final.csv");
    CHECK(std::count(packing.begin(), packing.end(), '\n') == 61);
    CHECK(std::filesystem::exists(world / "checkpoint.bin"));
    CHECK(std::filesystem::exists(world / "particles.pvd"));
  }
}

TEST_CASE("mpi run: a checkpoint resumes on another rank count, decomposed or on one process", "[mpi]") {
  // Stopped part-way through the seat (after its last checkpoint there), then resumed three ways.
  const auto whole = test::fresh_dir(fmt::format("mpi_resume_whole_{}of{}", world_rank(), world_size()));
  const RunSummary reference = run(tiny_gyratory(), whole, false);
  const long long stop_at = reference.steps / 2;

  // 1. Written decomposed, resumed decomposed and (a copy) on one process.
  const auto a = shared_dir("resume_a");
  const auto b = shared_dir("resume_b");
  CHECK_FALSE(run(tiny_gyratory(), a, true, stop_at).finished);
  MPI_Barrier(MPI_COMM_WORLD);
  if (world_rank() == 0) std::filesystem::copy(a, b, std::filesystem::copy_options::recursive | std::filesystem::copy_options::overwrite_existing);
  MPI_Barrier(MPI_COMM_WORLD);
  const RunSummary again = run(tiny_gyratory(), a, true, 0, true);
  CHECK(again.resumed);
  // 2. Written on one process (System::save_state's form), resumed decomposed.
  const auto c = shared_dir("resume_c");
  if (world_rank() == 0) CHECK_FALSE(run(tiny_gyratory(), c, false, stop_at).finished);
  MPI_Barrier(MPI_COMM_WORLD);
  const RunSummary from_one = run(tiny_gyratory(), c, true, 0, true);
  CHECK(from_one.resumed);
  for (const RunSummary* r : {&again, &from_one}) {
    REQUIRE(r->gyrations.size() == 3);
    const double worst = largest_height_difference(r->gyrations, reference.gyrations);
    INFO("resumed on " << world_size() << " rank(s): largest height difference " << worst * 1e3 << " mm");
    CHECK(worst < 0.05e-3);
  }
  if (world_rank() == 0) {
    const RunSummary single = run(tiny_gyratory(), b, false, 0, true);
    CHECK(single.resumed);
    REQUIRE(single.gyrations.size() == 3);
    const double worst = largest_height_difference(single.gyrations, reference.gyrations);
    INFO("a decomposed run's checkpoint resumed on one process: largest height difference " << worst * 1e3 << " mm");
    CHECK(worst < 0.05e-3);
  }
  MPI_Barrier(MPI_COMM_WORLD);
}

namespace {

std::string bundled(const std::string& name) { return read_file(paper::data_dir() / "scenes" / name); }

std::string with_seed(std::string text, int from, int to) {
  const std::string key = fmt::format("seed: {}", from);
  const auto at = text.find(key);
  REQUIRE(at != std::string::npos);
  return text.replace(at, key.size(), fmt::format("seed: {}", to));
}

// Rank `from`'s values on every rank.
std::vector<double> from_rank(int from, std::vector<double> values) {
  unsigned long long n = values.size();
  MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, from, MPI_COMM_WORLD);
  values.resize(n);
  MPI_Bcast(values.data(), static_cast<int>(n), MPI_DOUBLE, from, MPI_COMM_WORLD);
  return values;
}

double rms_difference(const std::vector<double>& a, const std::vector<double>& b) {
  const std::size_t n = std::min(a.size(), b.size());
  double sum = 0.0;
  for (std::size_t k = 0; k < n; ++k) sum += (a[k] - b[k]) * (a[k] - b[k]);
  return n > 0 ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
}

// The outcome of a bundled scene on the ranks against one process, within the spread over seeds.
// Ranks in turn run three packings on their own (the bundled seed and the next two), then all ranks
// run the bundled packing decomposed. The ranks add forces in another order, so after a chaotic pour
// the decomposed run is, at worst, another packing of the same mixture: its distance to the
// one-process run must stay within twice the packings' mean distance to each other. `measure` turns
// a run into the compared numbers (rms over them).
void check_against_seeds(const std::string& scene, int seed, const std::string& name,
                         const std::function<std::vector<double>(const RunSummary&)>& measure) {
  const std::string text = bundled(scene);
  std::vector<std::vector<double>> seeds(3);
  for (int k = 0; k < 3; ++k) {
    const int by = k % world_size();
    std::vector<double> mine;
    if (world_rank() == by) {
      const auto own = test::fresh_dir(fmt::format("mpi_{}_seed{}_{}ranks", name, seed + k, world_size()));
      mine = measure(run(k == 0 ? text : with_seed(text, seed, seed + k), own, false));
    }
    seeds[static_cast<std::size_t>(k)] = from_rank(by, mine);
  }
  const std::vector<double> decomposed = measure(run(text, shared_dir(name), true));
  const double ranks = rms_difference(decomposed, seeds[0]);
  const double packings = (rms_difference(seeds[0], seeds[1]) + rms_difference(seeds[0], seeds[2]) + rms_difference(seeds[1], seeds[2])) / 3.0;
  INFO(scene << " on " << world_size() << " ranks against one process: rms difference " << ranks
             << "; the packings of seeds " << seed << ", " << seed + 1 << " and " << seed + 2 << " differ by " << packings
             << " on average (" << decomposed.size() << " values; the packings " << seeds[0].size() << ", " << seeds[1].size()
             << " and " << seeds[2].size() << ")");
  WARN(scene << ": ranks against one process " << ranks << ", packings against each other " << packings);
  // As many values as the packings give, within a factor of 2 (a gyratory's count to its stop height
  // varies widely: near 55 mm a gyration gains a few hundredths of a millimetre).
  std::size_t fewest = seeds[0].size(), most = seeds[0].size();
  for (const auto& v : seeds) {
    fewest = std::min(fewest, v.size());
    most = std::max(most, v.size());
  }
  CHECK(decomposed.size() > 0);
  CHECK(2 * decomposed.size() >= fewest);
  CHECK(decomposed.size() <= 2 * most);
  CHECK(ranks < 2.0 * packings);
}

}  // namespace

TEST_CASE("mpi run: gyratory_small's height per gyration on the ranks is one process's within the spread over seeds",
          "[mpi][slow]") {
  check_against_seeds("gyratory_small.yaml", 3, "gyratory_small", [](const RunSummary& s) {
    std::vector<double> mm;
    for (const GyrationRow& g : s.gyrations) mm.push_back(g.height_m * 1e3);
    return mm;
  });
}

TEST_CASE("mpi run: roller_small's air void per sector after two passes on the ranks is one process's within the spread over seeds",
          "[mpi][slow]") {
  check_against_seeds("roller_small.yaml", 4, "roller_small", [](const RunSummary& s) {
    std::vector<double> points;
    if (s.passes.size() == 3) {
      for (const double v : s.passes[2].cell_air_void) points.push_back(100.0 * v);
    }
    return points;
  });
}

namespace {

// The contact lines a snapshot holds (its Piece's NumberOfLines).
long lines_in(const std::filesystem::path& vtp) {
  const std::string text = read_file(vtp);
  const auto at = text.find("NumberOfLines=\"");
  REQUIRE(at != std::string::npos);
  return std::stol(text.substr(at + 15));
}

}  // namespace

TEST_CASE("mpi run: snapshots of a decomposed run hold every contact line once", "[mpi]") {
  std::string text = tiny_gyratory();
  const std::string output = "output: {checkpoint_every: 0.01 s}";
  const auto at = text.find(output);
  REQUIRE(at != std::string::npos);
  text.replace(at, output.size(), "output: {checkpoint_every: 0.01 s, snapshot_every: 0.05 s, contacts: true}");
  const auto world = shared_dir("contacts_world");
  const auto one = test::fresh_dir(fmt::format("mpi_contacts_one_{}of{}", world_rank(), world_size()));
  run(text, world, true);
  run(text, one, false);
  MPI_Barrier(MPI_COMM_WORLD);
  if (world_rank() != 0) return;
  // Mid-pour (0.1 s) and gyrating (0.3 s): the lines of one process. The runs agree to rounding, so
  // by the later snapshot a few pairs within rounding of touching may count on one side only (2 and
  // 4 ranks cut by work: 100 against 98); a pair across ranks counted twice or not at all would be
  // dozens.
  for (const char* snap : {"particles_00002.vtp", "particles_00006.vtp"}) {
    const long d = lines_in(world / snap), s = lines_in(one / snap);
    INFO(snap << ": " << d << " contact lines decomposed, " << s << " on one process");
    CHECK(std::abs(d - s) <= 3);
    CHECK(s > 30);
  }
  CHECK(lines_in(world / "particles_00002.vtp") == lines_in(one / "particles_00002.vtp"));
}
