// stickslip basin and map through the built CLI (STICKSLIP_CLI), as a user runs them: bad input
// is refused before anything is computed, with exit status 2 and one line; checkpoint folders and
// their chunk files are verified (sweep/chunks.hpp: the header with the run's key checksum and
// the bytes' checksum, then every enum and count of every sample); under mpirun (STICKSLIP_MPIEXEC,
// when the build has MPI) every refusal ends the job with status 2 and one line from rank 0; a
// file of initial states without a column for some state starts it at the model's initial state.
//
// Oracles: the chart's own message for the same grid (map reuses its rule); the CRC-64/XZ check
// value of "123456789" from the CRC catalogue (0x995DC9BBDF1939FA); chunk files written here from
// the format of sweep/chunks.hpp; the belt's initial state y0 = v_b, z0 = 1.1e-5 m (docs/basin.md,
// "Samples"); an uninterrupted run's map.csv against a resumed one, byte for byte.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_folder.hpp"
#include "stickslip/sweep/chunks.hpp"

namespace fs = std::filesystem;
using stickslip::crc64;
using stickslip::testing_cli::CliRun;
using stickslip::testing_cli::Hardening;
using stickslip::testing_cli::run;
using stickslip::testing_cli::slurp;

namespace {

// A small map: 3 x 3 cells, 3 rows (chunks), a few milliseconds each; `changed` replaces the
// values of some of its options (each option may be given once).
std::vector<std::string> small_map_with(const std::vector<std::pair<std::string, std::string>>& changed) {
  std::vector<std::pair<std::string, std::string>> o = {
      {"--x", "sigma2"}, {"--x-range", "60:110"}, {"--nx", "3"},  {"--y", "vb"},        {"--y-range", "0.001:0.003"},
      {"--ny", "3"},     {"--t-end", "20"},       {"--threads", "1"}};
  for (const auto& [k, v] : changed)
    for (auto& [ok, ov] : o)
      if (ok == k) ov = v;
  std::vector<std::string> a{"map", "--no-figures", "--quiet"};
  for (const auto& [k, v] : o) a.insert(a.end(), {k, v});
  return a;
}
const std::vector<std::string> small_map = small_map_with({});

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& more) {
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

// A run under `timeout` (a refusal that computes first would run for hours), and its wall time.
struct TimedRun {
  CliRun r;
  double seconds = 0;
};
TimedRun timed_run(const std::vector<std::string>& args) {
  std::vector<std::string> argv{"/usr/bin/timeout", "60", STICKSLIP_CLI};
  argv.insert(argv.end(), args.begin(), args.end());
  const auto t0 = std::chrono::steady_clock::now();
  const auto p = stickslip::testing_process::run_process(argv);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return {{p.status, p.out, p.err}, s};
}

// Bounded well above a refusal's start-up (about 20 ms; a sanitized build on a busy machine a few
// hundred) and far below any computation of these grids (hours).
constexpr double refusal_seconds = 2.0;

std::string read_binary(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
void write_binary(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
}

// A chunk file as sweep/chunks.hpp lays it out: "SSCHUNK1", the chunk number, CRC-64 of the
// run's key, the byte count, CRC-64 of the bytes, the bytes.
std::string chunk_file(std::uint64_t chunk, const std::string& key, const std::string& bytes) {
  std::string f = "SSCHUNK1";
  for (std::uint64_t w : {chunk, crc64(key), std::uint64_t(bytes.size()), crc64(bytes)})
    f.append(reinterpret_cast<const char*>(&w), sizeof w);
  return f + bytes;
}
constexpr std::size_t header_bytes = 40, sample_bytes = 11 * sizeof(double);

// Field `field` of sample `sample` of a chunk's bytes set to `v` (the layout of basin.cpp).
std::string with_field(std::string bytes, std::size_t sample, std::size_t field, double v) {
  std::memcpy(bytes.data() + sample * sample_bytes + field * sizeof(double), &v, sizeof v);
  return bytes;
}

std::string hex16(std::uint64_t v) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

// The values of one column of a CSV written by stickslip (header "name [unit]").
std::vector<double> column(const fs::path& csv, const std::string& header) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream hs(line);
  for (std::string h; std::getline(hs, h, ',');) names.push_back(h);
  const auto at = std::find(names.begin(), names.end(), header) - names.begin();
  EXPECT_LT(std::size_t(at), names.size()) << header << " in " << line;
  std::vector<double> out;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::string cell;
    for (long i = 0; i <= at; ++i) std::getline(ls, cell, ',');
    out.push_back(std::stod(cell));
  }
  return out;
}

}  // namespace

using BasinMapCli = Hardening;

// ---- everything is checked before anything is computed -----------------------------------------

TEST_F(BasinMapCli, MapWithAnEmptyRangeIsRefusedBeforeAnyRow) {
  const fs::path ck = dir / "ck";
  const TimedRun t = timed_run({"map", "--x-range", "2:2", "--nx", "41", "--ny", "31", "--quiet", "--checkpoint",
                                ck.string()});
  EXPECT_EQ(t.r.status, 2);
  EXPECT_EQ(t.r.err, "stickslip: error: --x-range for sigma2: 2:2 is empty or inverted (allowed: A < B)\n");
  EXPECT_LT(t.seconds, refusal_seconds);
  EXPECT_FALSE(fs::exists(ck));  // no folder, no chunk: nothing was computed
}

TEST_F(BasinMapCli, MapGridOverTheChartsCellLimitIsRefusedWithTheChartsMessage) {
  const fs::path ck = dir / "ck";
  const TimedRun t =
      timed_run({"map", "--nx", "100000", "--ny", "100000", "--quiet", "--checkpoint", ck.string()});
  const std::string message =
      "--nx 100000 --ny 100000: grid out of range (allowed: nx, ny >= 2 and nx * ny <= 100000000)";
  EXPECT_EQ(t.r.status, 2);
  EXPECT_EQ(t.r.err, "stickslip: error: " + message + "\n");
  EXPECT_LT(t.seconds, refusal_seconds);
  EXPECT_FALSE(fs::exists(ck));
  // The same rule and words as the chart's for the same grid.
  EXPECT_EQ(run({"chart", "--nx", "100000", "--ny", "100000", "--quiet"}).err, "stickslip: error: " + message + "\n");
}

TEST_F(BasinMapCli, MapNxRangeInHelpIsTheRangeItsMessageStates) {
  const CliRun help = run("map --help");
  ASSERT_EQ(help.status, 0);
  const auto line_of = [&](const std::string& option) {
    const auto at = help.out.find("  " + option + " ");
    return at == std::string::npos ? std::string() : help.out.substr(at, help.out.find('\n', at) - at);
  };
  EXPECT_NE(line_of("--nx").find("(2 .. 100000)"), std::string::npos) << line_of("--nx");
  EXPECT_NE(line_of("--ny").find("(2 .. 100000)"), std::string::npos) << line_of("--ny");
  expect_error(small_map_with({{"--nx", "1"}}), "--nx 1 is out of range (allowed: an integer from 2 to 100000)");
  expect_error(small_map_with({{"--ny", "1"}}), "--ny 1 is out of range (allowed: an integer from 2 to 100000)");
}

TEST_F(BasinMapCli, MapCornerOutsideTheParametersIsRefusedBeforeAnyRow) {
  // Fs from 1.2 to 1.5 and Fc from 0.5 to 1.4 are each valid with the other at its default (Fs >=
  // Fc = 1, Fc <= Fs = 1.5), but the corner Fs = 1.2, Fc = 1.4 is not: the rows below it were
  // computed before the first one that holds it failed.
  const fs::path ck = dir / "ck";
  const TimedRun t = timed_run({"map", "--x", "Fs", "--x-range", "1.2:1.5", "--y", "Fc", "--y-range", "0.5:1.4",
                                "--nx", "3", "--ny", "3", "--t-end", "20", "--threads", "1", "--quiet",
                                "--checkpoint", ck.string()});
  EXPECT_EQ(t.r.status, 2);
  EXPECT_EQ(t.r.err, "stickslip: error: map corner (Fs=1.2, Fc=1.4): parameter Fs = 1.2 is out of range (allowed: "
                     "Fs >= Fc = 1.4 N)\n");
  EXPECT_FALSE(fs::exists(ck));
}

TEST_F(BasinMapCli, BasinStudyValueBreakingAConstraintIsRefusedBeforeAnyChunk) {
  // Fs = 1.5, 1.0, 0.5: each within Fs's own range, the last below Fc = 1.
  const fs::path ck = dir / "ck";
  const TimedRun t = timed_run({"basin", "--box", "y:-1e-4:1e-4", "--samples", "8", "--param", "Fs", "--from", "1.5",
                                "--to", "0.5", "--n", "3", "--t-end", "5", "--threads", "1", "--quiet",
                                "--checkpoint", ck.string()});
  EXPECT_EQ(t.r.status, 2);
  EXPECT_EQ(t.r.err,
            "stickslip: error: --param Fs = 0.5: parameter Fs = 0.5 is out of range (allowed: Fs >= Fc = 1 N)\n");
  EXPECT_FALSE(fs::exists(ck));
}

TEST_F(BasinMapCli, BasinWithMoreSamplesInAllThanTheLimitIsRefused) {
  const TimedRun t = timed_run({"basin", "--box", "y:-1e-4:1e-4", "--samples", "100000000", "--param", "sigma2",
                                "--from", "50", "--to", "60", "--n", "2", "--quiet"});
  EXPECT_EQ(t.r.status, 2);
  EXPECT_EQ(t.r.err, "stickslip: error: 100000000 samples at each of 2 values are 200000000 in all (allowed: "
                     "samples * n <= 100000000)\n");
  EXPECT_LT(t.seconds, refusal_seconds);
}

// ---- checkpoint chunk files are verified --------------------------------------------------------

TEST(ChunkChecksum, IsCrc64XzOfTheCatalogue) {
  EXPECT_EQ(crc64("123456789"), 0x995DC9BBDF1939FAull);
  EXPECT_EQ(crc64(""), 0ull);
}

TEST_F(BasinMapCli, ResumedMapIsTheSameBytesAsAnUninterruptedOne) {
  const fs::path ck = dir / "ck";
  ASSERT_EQ(run(with(small_map, {"--out", (dir / "whole").string()})).status, 0);
  ASSERT_EQ(run(with(small_map, {"--checkpoint", ck.string(), "--out", (dir / "first").string()})).status, 0);
  fs::remove(ck / "chunk-00000001.bin");  // as if killed before row 1 was stored
  const CliRun r = run(with(small_map, {"--checkpoint", ck.string(), "--resume", "--out", (dir / "resumed").string()}));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(read_binary(dir / "resumed" / "map.csv"), read_binary(dir / "whole" / "map.csv"));
  // Each chunk file: its header, then one row of 3 cells.
  EXPECT_EQ(fs::file_size(ck / "chunk-00000001.bin"), header_bytes + 3 * sample_bytes);
}

TEST_F(BasinMapCli, CheckpointChunkThatIsDamagedOrTruncatedIsRefusedWithItsName) {
  const fs::path ck = dir / "ck";
  ASSERT_EQ(run(with(small_map, {"--checkpoint", ck.string()})).status, 0);
  const std::vector<std::string> resume = with(small_map, {"--checkpoint", ck.string(), "--resume"});
  const std::string f1 = read_binary(ck / "chunk-00000001.bin");
  std::string flipped = f1;
  flipped.back() ^= 0x01;
  write_binary(ck / "chunk-00000001.bin", flipped);
  const std::string payload = flipped.substr(header_bytes);
  std::uint64_t stored = 0;
  std::memcpy(&stored, flipped.data() + 32, sizeof stored);
  expect_error(resume, "--checkpoint " + ck.string() + ": chunk-00000001.bin is damaged (the checksum of its results is " +
                           hex16(crc64(payload)) + ", its header says " + hex16(stored) +
                           "); remove that file to compute its chunk again");
  write_binary(ck / "chunk-00000001.bin", f1.substr(0, 30));
  expect_error(resume, "--checkpoint " + ck.string() + ": chunk-00000001.bin is truncated (30 bytes, less than its "
                       "40-byte header); remove that file to compute its chunk again");
  write_binary(ck / "chunk-00000001.bin", f1.substr(0, f1.size() - 8));
  expect_error(resume, "--checkpoint " + ck.string() + ": chunk-00000001.bin is truncated or too long (its header "
                       "says 264 bytes of results, it holds 256); remove that file to compute its chunk again");
  // Renamed to another chunk's number.
  write_binary(ck / "chunk-00000001.bin", f1);
  fs::rename(ck / "chunk-00000002.bin", ck / "chunk-00000007.bin");
  expect_error(resume, "--checkpoint " + ck.string() + ": chunk-00000007.bin is not a chunk of this run (allowed: "
                       "chunk 0 .. 2); remove that file to compute its chunk again");
  fs::rename(ck / "chunk-00000007.bin", ck / "chunk-00000000.bin");
  expect_error(resume, "--checkpoint " + ck.string() + ": chunk-00000000.bin holds chunk 2 (allowed: 0, the number "
                       "in its name); remove that file to compute its chunk again");
}

TEST_F(BasinMapCli, CheckpointChunkWithAnUnknownKindStatusOrCountIsRefused) {
  const fs::path ck = dir / "ck";
  ASSERT_EQ(run(with(small_map, {"--checkpoint", ck.string()})).status, 0);
  const std::vector<std::string> resume = with(small_map, {"--checkpoint", ck.string(), "--resume"});
  const std::string key = read_binary(ck / "run.key");
  const std::string row = read_binary(ck / "chunk-00000000.bin").substr(header_bytes);
  ASSERT_EQ(row.size(), 3 * sample_bytes);
  const std::string tail = "; remove that file to compute its chunk again";
  const std::string where = "--checkpoint " + ck.string() + ": chunk-00000000.bin holds a bad result: ";
  // Valid headers and checksums around bad values: only the decoding can tell.
  write_binary(ck / "chunk-00000000.bin", chunk_file(0, key, with_field(row, 0, 0, 7)));  // kind
  expect_error(resume, where + "cell 0: kind 7 (allowed: 0 equilibrium, 1 cycle, 2 undecided)" + tail);
  write_binary(ck / "chunk-00000000.bin", chunk_file(0, key, with_field(row, 1, 8, 99)));  // status
  expect_error(resume, where + "cell 1: status 99 (allowed: 0 .. 4, an integration status)" + tail);
  write_binary(ck / "chunk-00000000.bin", chunk_file(0, key, with_field(row, 2, 0, 0.5)));  // kind, not an integer
  expect_error(resume, where + "cell 2: kind 0.5 (allowed: 0 equilibrium, 1 cycle, 2 undecided)" + tail);
  write_binary(ck / "chunk-00000000.bin", chunk_file(0, key, with_field(row, 0, 7, -3)));  // steps
  expect_error(resume, where + "cell 0: steps -3 (allowed: a count, 0 or more)" + tail);
  write_binary(ck / "chunk-00000000.bin", chunk_file(0, key, row.substr(0, 2 * sample_bytes)));  // a cell short
  expect_error(resume, where + "176 bytes (allowed: 264, 3 cells of 88 bytes)" + tail);
  // The good row back: the run is resumed.
  write_binary(ck / "chunk-00000000.bin", chunk_file(0, key, row));
  EXPECT_EQ(run(resume).status, 0);
}

TEST_F(BasinMapCli, CheckpointChunkOfAnotherRunIsRefused) {
  const fs::path a = dir / "a", b = dir / "b";
  ASSERT_EQ(run(with(small_map, {"--checkpoint", a.string()})).status, 0);
  ASSERT_EQ(run(with(small_map, {"--checkpoint", b.string(), "--set", "sigma1=300"})).status, 0);
  fs::copy_file(b / "chunk-00000001.bin", a / "chunk-00000001.bin", fs::copy_options::overwrite_existing);
  expect_error(with(small_map, {"--checkpoint", a.string(), "--resume"}),
               "--checkpoint " + a.string() + ": chunk-00000001.bin belongs to another run (its key checksum " +
                   hex16(crc64(read_binary(b / "run.key"))) + " is not " + hex16(crc64(read_binary(a / "run.key"))) +
                   ", that of run.key); remove that file to compute its chunk again");
}

TEST_F(BasinMapCli, CheckpointChunksWithoutTheirRunKeyAreNotAdopted) {
  const fs::path ck = dir / "ck";
  ASSERT_EQ(run(with(small_map, {"--checkpoint", ck.string()})).status, 0);
  fs::remove(ck / "run.key");
  const std::string message = "--checkpoint " + ck.string() +
                              " holds chunk files but no run.key: their run cannot be told, so they are not taken "
                              "(allowed: a new folder, an empty one, or the checkpoint folder of this run, with its "
                              "run.key)";
  expect_error(with(small_map, {"--checkpoint", ck.string()}), message);
  expect_error(with(small_map, {"--checkpoint", ck.string(), "--resume"}), message);
  EXPECT_FALSE(fs::exists(ck / "run.key"));  // no fresh key written over them
}

// ---- a checkpoint folder is new, empty, or this run's ------------------------------------------

TEST_F(BasinMapCli, CheckpointIntoAnUnrelatedFolderIsRefusedAndLeftAlone) {
  const fs::path mine = write("mine/notes.txt", "my notes\n").parent_path();
  const std::string message = "--checkpoint " + mine.string() +
                              " is a folder that is not empty and holds no run.key (allowed: a new folder, an empty "
                              "one, or the checkpoint folder of this run, with --resume)";
  expect_error(with(small_map, {"--checkpoint", mine.string()}), message);
  expect_error(with(small_map, {"--checkpoint", mine.string(), "--resume"}), message);
  EXPECT_EQ(entries(mine), std::vector<std::string>{"notes.txt"});
  EXPECT_EQ(slurp(mine / "notes.txt"), "my notes\n");
  // An empty folder is taken.
  fs::create_directories(dir / "empty");
  EXPECT_EQ(run(with(small_map, {"--checkpoint", (dir / "empty").string()})).status, 0);
  EXPECT_TRUE(fs::exists(dir / "empty" / "run.key"));
}

TEST_F(BasinMapCli, CheckpointInsideOutIsRefused) {
  const fs::path out = dir / "out";
  expect_error(with(small_map, {"--checkpoint", (out / "ck").string(), "--out", out.string()}),
               "--checkpoint " + (out / "ck").string() + " is --out " + out.string() +
                   " or inside it (the output replaces that folder as a whole, and the checkpoint with it; "
                   "allowed: a folder outside --out)");
  EXPECT_FALSE(fs::exists(out));
}

// ---- initial states from a file ------------------------------------------------------------------

TEST_F(BasinMapCli, InitialStatesFileWithoutAColumnStartsThatStateAtTheModelsInitialState) {
  // The belt starts at x0 = 0.01 m, y0 = v_b, z0 = 1.1e-5 m (docs/basin.md, "Samples").
  const fs::path xz = write("xz.csv", "x,z\n0.0124,2e-6\n0.0123,3e-6\n");
  ASSERT_EQ(run({"basin", "--initial-states", xz.string(), "--set", "vb=0.002", "--t-end", "1", "--no-figures",
                 "--quiet", "--out", (dir / "xz").string()})
                .status,
            0);
  EXPECT_EQ(column(dir / "xz" / "samples.csv", "y [m/s]"), (std::vector<double>{0.002, 0.002}));
  EXPECT_EQ(column(dir / "xz" / "samples.csv", "z [m]"), (std::vector<double>{2e-6, 3e-6}));
  const fs::path yx = write("yx.csv", "y,x\n0.0003,0.0124\n");
  ASSERT_EQ(run({"basin", "--initial-states", yx.string(), "--t-end", "1", "--no-figures", "--quiet", "--out",
                 (dir / "yx").string()})
                .status,
            0);
  EXPECT_EQ(column(dir / "yx" / "samples.csv", "z [m]"), std::vector<double>{1.1e-5});
  EXPECT_EQ(column(dir / "yx" / "samples.csv", "x [m]"), std::vector<double>{0.0124});
  EXPECT_NE(run("basin --help").out.find("a state without a column starts at the model's initial state"),
            std::string::npos);
}

// ---- under mpirun ---------------------------------------------------------------------------------

#ifdef STICKSLIP_MPIEXEC
namespace {
// `mpirun [-q] --allow-run-as-root --oversubscribe -n K stickslip ARGS` (-q: without mpirun's own
// notice of a non-zero exit status, which no process can silence).
CliRun mpirun(int k, const std::vector<std::string>& args, bool quiet = true) {
  std::vector<std::string> argv{STICKSLIP_MPIEXEC};
  if (quiet) argv.push_back("-q");
  argv.insert(argv.end(), {"--allow-run-as-root", "--oversubscribe", "-n", std::to_string(k), STICKSLIP_CLI});
  argv.insert(argv.end(), args.begin(), args.end());
  const auto p = stickslip::testing_process::run_process(argv);
  return {p.status, p.out, p.err};
}
std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}
}  // namespace

TEST_F(BasinMapCli, MpiRefusedCheckpointEndsTheJobWithStatusTwoAndOneLine) {
  const fs::path mine = write("mine/notes.txt", "my notes\n").parent_path();
  const std::string line = "stickslip: error: --checkpoint " + mine.string() +
                           " is a folder that is not empty and holds no run.key (allowed: a new folder, an empty "
                           "one, or the checkpoint folder of this run, with --resume)\n";
  const std::vector<std::string> args = with(small_map, {"--checkpoint", mine.string(), "--out", (dir / "o").string()});
  const CliRun q = mpirun(2, args);
  EXPECT_EQ(q.status, 2);
  EXPECT_EQ(q.err, line);
  // Without -q: mpirun's notice of rank 0's exit status follows, but no MPI_ABORT banner, and
  // the line once, whole.
  const CliRun r = mpirun(2, args, false);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.rfind(line, 0), 0u) << r.err;
  EXPECT_NE(r.err.find("Process name: [["), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(",1],0]"), std::string::npos) << r.err;  // rank 0 is the process that failed
  EXPECT_EQ(count(r.err, "stickslip:"), 1u) << r.err;
  EXPECT_EQ(r.err.find("MPI_ABORT"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "o"));
  EXPECT_EQ(entries(mine), std::vector<std::string>{"notes.txt"});
}

TEST_F(BasinMapCli, MpiBadInputOnEveryRankIsOneLine) {
  // Refused in the command's checks (every rank), and by the parser (every rank).
  const CliRun a = mpirun(2, {"map", "--x-range", "2:2", "--quiet"});
  EXPECT_EQ(a.status, 2);
  EXPECT_EQ(a.err, "stickslip: error: --x-range for sigma2: 2:2 is empty or inverted (allowed: A < B)\n");
  const CliRun b = mpirun(2, {"map", "--nx", "-1", "--quiet"});
  EXPECT_EQ(b.status, 2);
  EXPECT_EQ(b.err, "stickslip: error: --nx -1 is out of range (allowed: an integer from 2 to 100000)\n");
}

TEST_F(BasinMapCli, MpiBadInputOnOneRankOnlyIsReportedOnceByRankZero) {
  // Two programs in one job (mpirun's "A : B"): rank 1 alone has an empty range.
  std::vector<std::string> argv = with(small_map, {"--out", (dir / "o").string()});
  argv.insert(argv.end(), {":", "-n", "1", STICKSLIP_CLI});
  argv = with(argv, small_map_with({{"--x-range", "5:5"}}));
  const CliRun r = mpirun(1, argv);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "stickslip: error: --x-range for sigma2: 5:5 is empty or inverted (allowed: A < B)\n");
  EXPECT_FALSE(fs::exists(dir / "o"));
}

TEST_F(BasinMapCli, MpiDamagedChunkOnResumeEndsTheJobWithStatusTwoAndOneLine) {
  const fs::path ck = dir / "ck";
  ASSERT_EQ(mpirun(2, with(small_map, {"--checkpoint", ck.string()})).status, 0);
  const std::string key = read_binary(ck / "run.key");
  const std::string row = read_binary(ck / "chunk-00000002.bin").substr(header_bytes);
  write_binary(ck / "chunk-00000002.bin", chunk_file(2, key, with_field(row, 0, 0, 7)));
  const CliRun r = mpirun(2, with(small_map, {"--checkpoint", ck.string(), "--resume"}));
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "stickslip: error: --checkpoint " + ck.string() +
                       ": chunk-00000002.bin holds a bad result: cell 0: kind 7 (allowed: 0 equilibrium, 1 cycle, 2 "
                       "undecided); remove that file to compute its chunk again\n");
  // Resumed under mpirun once the file is good again: the same bytes as with threads.
  write_binary(ck / "chunk-00000002.bin", chunk_file(2, key, row));
  ASSERT_EQ(mpirun(2, with(small_map, {"--checkpoint", ck.string(), "--resume", "--out", (dir / "m").string()})).status,
            0);
  ASSERT_EQ(run(with(small_map, {"--out", (dir / "t").string()})).status, 0);
  EXPECT_EQ(read_binary(dir / "m" / "map.csv"), read_binary(dir / "t" / "map.csv"));
}
#endif
