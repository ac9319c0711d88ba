// What keeps a run's results honest when things go wrong around it: one run per output
// folder (a second one, another process or another lock, is refused naming the holder's
// PID), pressure solves that end above their tolerance are marked in diagnostics.csv, warned
// about, and stop the run far above it, and bad paths anywhere (over-long, symlink loops, a
// folder as the case file) end in one line and exit 1, never an abort. A process killed with
// SIGKILL resumes from its last whole checkpoint set and ends byte for byte where an
// uninterrupted run ends.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "libgeom/core/output_lock.hpp"
#include "libsolver/case/case.hpp"
#include "libsolver/io/diagnostics_columns.hpp"
#include "libsolver/run/simulation.hpp"
#include "support.hpp"

using namespace gisim;
using namespace gisim::solver;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

const std::string kGisim = std::string(GISIM_TOOLS_DIR) + "/gisim";

json small_case() { return test::small_drop_case(6); }

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("gisim_safety_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::string write_json(const fs::path& dir, const std::string& name, const json& j) {
  const fs::path p = dir / name;
  std::ofstream(p) << j.dump(2);
  return p.string();
}

// Runs a shell command; returns its exit status and fills `output` with stdout+stderr.
int shell(const std::string& command, std::string* output) {
  const std::string log = fs::temp_directory_path() / ("gisim_safety_log_" + std::to_string(::getpid()));
  const int status = std::system((command + " > " + log + " 2>&1").c_str());
  std::ifstream in(log);
  *output = std::string(std::istreambuf_iterator<char>(in), {});
  fs::remove(log);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

long lines(const std::string& text) { return long(std::count(text.begin(), text.end(), '\n')); }

}  // namespace

TEST(OutputLock, SecondRunIntoOneFolderIsRefusedNamingThePid) {
  const fs::path dir = scratch("lock");
  const std::string case_path = write_json(dir, "case.json", small_case());
  const std::string out = (dir / "out").string();
  // Another process holds the folder: this test process, as `gisim run` would.
  {
    core::OutputFolderLock holder(out, "gisim run");
    std::string output;
    EXPECT_EQ(shell(kGisim + " run " + case_path + " --quiet --threads 1 --out " + out, &output), 1);
    EXPECT_NE(
        output.find("another run (gisim run, PID " + std::to_string(::getpid()) + ") is writing into this folder"),
        std::string::npos)
        << output;
    EXPECT_EQ(lines(output), 1) << output;
    EXPECT_FALSE(fs::exists(dir / "out" / "diagnostics.csv"));  // refused before writing anything
  }
  // A simulation holds its folder for its lifetime: a second one in this process is refused.
  const Case c = parse_case(small_case(), case_path);
  RunOptions o;
  o.output_directory = out;
  o.quiet = true;
  {
    Simulation first(c, o);
    try {
      Simulation second(c, o);
      ADD_FAILURE() << "second simulation into one folder accepted";
    } catch (const CaseError& e) {
      EXPECT_NE(std::string(e.what()).find("PID " + std::to_string(::getpid())), std::string::npos) << e.what();
    }
  }
  EXPECT_NO_THROW(Simulation again(c, o));  // released with the first
  fs::remove_all(dir);
}

TEST(PressureSolve, FailedSolvesAreMarkedWarnedAndStopTheRunFarAboveTolerance) {
  const fs::path dir = scratch("pressure");
  // One PCG iteration cannot reach 1e-9 on this drop: every step's solve fails.
  json j = small_case();
  j["pressure"] = {{"max_iterations", 1}, {"max_residual_ratio", 1e12}};
  const Case lenient = parse_case(j, "case.json");
  EXPECT_EQ(lenient.flow.poisson_max_residual_ratio, 1e12);
  EXPECT_EQ(parse_case(small_case(), "case.json").flow.poisson_max_residual_ratio, 1e3);  // the default
  EXPECT_EQ(to_json(lenient)["pressure"]["max_residual_ratio"], 1e12);                    // echoed by gisim check
  RunOptions o;
  o.output_directory = (dir / "lenient").string();
  o.quiet = true;
  testing::internal::CaptureStderr();
  const RunSummary s = run_case(lenient, o);
  const std::string warnings = testing::internal::GetCapturedStderr();
  EXPECT_EQ(s.failed_pressure_solves, 6);
  // Rate-limited: the first failure is reported, the next ones within 10 s are not.
  EXPECT_NE(warnings.find("warning: step 1: pressure solve not converged"), std::string::npos) << warnings;
  EXPECT_EQ(lines(warnings), 1) << warnings;
  auto column = [&](const char* name) {
    std::ifstream csv(dir / "lenient" / "diagnostics.csv");
    std::string header, row;
    std::getline(csv, header);
    std::vector<std::string> names;
    std::stringstream hs(header);
    for (std::string f; std::getline(hs, f, ',');) names.push_back(f);
    const auto col = std::find(names.begin(), names.end(), name);
    EXPECT_NE(col, names.end()) << header;
    std::vector<std::string> values;
    while (std::getline(csv, row)) {
      std::stringstream rs(row);
      std::string f;
      for (long i = 0; i <= col - names.begin(); ++i) std::getline(rs, f, ',');
      values.push_back(f);
    }
    return values;
  };
  EXPECT_EQ(column(columns::poisson_converged.name),
            (std::vector<std::string>{"1", "0", "0", "0", "0", "0", "0"}));  // row 0: no solve
  // Each failed first solve was retried with PCG + SMG (one iteration: the same limit) first.
  EXPECT_EQ(column(columns::poisson_retry_iterations.name),
            (std::vector<std::string>{"0", "1", "1", "1", "1", "1", "1"}));

  // The default bound (1e3 x tolerance) stops the CLI run: exit 2, the step, the last checkpoint.
  j["pressure"] = {{"max_iterations", 1}};
  j["output"]["checkpoint_steps"] = 1;
  const std::string strict = write_json(dir, "strict.json", j);
  std::string output;
  const std::string out = (dir / "strict").string();
  EXPECT_EQ(shell(kGisim + " run " + strict + " --quiet --threads 1 --out " + out, &output), 2);
  EXPECT_NE(output.find("above pressure.max_residual_ratio = 1e+03"), std::string::npos) << output;
  EXPECT_NE(output.find("step 1: the pressure solve ended at relative residual"), std::string::npos) << output;
  EXPECT_NE(output.find("last checkpoint: none"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(dir / "strict" / "run_summary.json"));
  fs::remove_all(dir);
}

TEST(BadPaths, EndInOneLineAndExitOne) {
  const fs::path dir = scratch("paths");
  const std::string case_path = write_json(dir, "case.json", small_case());
  fs::create_symlink(dir / "loop_a", dir / "loop_b");
  fs::create_symlink(dir / "loop_b", dir / "loop_a");
  const std::string loop = (dir / "loop_a" / "checkpoint.json").string();
  const std::string too_long = (dir / std::string(5000, 'x')).string();
  json with_loop_mesh = small_case();
  with_loop_mesh["structure"] = {{"mesh", (dir / "loop_a").string()}};
  const std::string loop_mesh_case = write_json(dir, "loop_mesh.json", with_loop_mesh);
  json with_long_mesh = small_case();
  with_long_mesh["structure"] = {{"mesh", too_long}};
  const std::string long_mesh_case = write_json(dir, "long_mesh.json", with_long_mesh);
  const std::string out = " --quiet --threads 1 --out " + (dir / "out").string();
  for (const std::string& command :
       {kGisim + " run " + case_path + out + " --restart " + loop,
        kGisim + " run " + case_path + out + " --restart " + too_long,
        kGisim + " run " + case_path + out + " --restart " + (dir / "out").string(),  // no checkpoint there
        kGisim + " run " + dir.string() + out,                                        // a folder as the case
        kGisim + " check " + (dir / "loop_a").string(), kGisim + " run " + loop_mesh_case + out,
        kGisim + " run " + long_mesh_case + out, kGisim + " run " + case_path + out + " --threads 0"}) {
    std::string output;
    EXPECT_EQ(shell(command, &output), 1) << command << "\n" << output;
    EXPECT_NE(output.find("gisim"), std::string::npos) << command << "\n" << output;
    EXPECT_EQ(output.find("terminate"), std::string::npos) << command << "\n" << output;
  }
  fs::remove_all(dir);
}

TEST(Sigkill, KilledProcessResumesFromItsLastWholeSetByteForByte) {
  const fs::path dir = scratch("sigkill");
  json j = small_case();
  j["time"]["max_steps"] = 40;
  j["output"]["checkpoint_steps"] = 3;
  const std::string case_path = write_json(dir, "case.json", j);
  const std::string run = kGisim + " run " + case_path + " --quiet --no-fields --threads 1 --out ";
  std::string output;
  ASSERT_EQ(shell(run + (dir / "whole").string(), &output), 0) << output;
  // SIGKILL once a set exists: no handler runs, whatever the process was writing is cut off.
  const std::string killed = (dir / "killed").string();
  const std::string script = run + killed + " & pid=$!; for i in $(seq 1 500); do [ -f " + killed +
                             "/checkpoint.json ] && break; sleep 0.01; done; kill -KILL $pid; wait $pid";
  EXPECT_EQ(shell("bash -c '" + script + "'", &output), 128 + SIGKILL) << output;
  ASSERT_FALSE(fs::exists(dir / "killed" / "run_summary.json")) << "the run ended before the kill";
  ASSERT_EQ(shell(run + killed + " --restart " + killed, &output), 0) << output;
  EXPECT_EQ(shell("cmp " + (dir / "whole" / "checkpoint.json").string() + " " + killed + "/checkpoint.json", &output),
            0)
      << output;
  auto rows = [](const fs::path& p) {  // the wall-clock column is the last of a fluid-only run
    std::ifstream in(p);
    std::vector<std::string> out;
    for (std::string line; std::getline(in, line);) out.push_back(line.substr(0, line.rfind(',')));
    return out;
  };
  EXPECT_EQ(rows(dir / "whole" / "diagnostics.csv"), rows(dir / "killed" / "diagnostics.csv"));
  fs::remove_all(dir);
}
