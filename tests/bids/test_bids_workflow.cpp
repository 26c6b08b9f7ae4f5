// The Snakemake workflow (workflow/Snakefile) on a 3-subject BIDS dataset of the shared T1s plus
// one unreadable T1 (workflow_dataset.hpp):
//   BidsWorkflow.Local   runs it on this machine; derivatives equal `layerlens mri`'s voxels
//   BidsWorkflow.Slurm   through a single-node Slurm started here (scripts/slurm_cluster.sh)
//   BidsWorkflow.Resume  killed half-way, unlocked and rerun: finishes the rest, nothing partial
// Local leaves its output for the other two to compare against (ctest fixture "bids_local").
// Each skips with a message without snakemake or the scans (Slurm: without root or Slurm).
#include <unistd.h>

#include <chrono>
#include <thread>

#include "workflow_dataset.hpp"

using namespace ll;
using namespace ll::test::bidswf;
namespace fs = std::filesystem;

namespace {

#define LL_REQUIRE_WORKFLOW()                                                           \
  do {                                                                                  \
    if (!haveSnakemake()) GTEST_SKIP() << "snakemake not installed (scripts/setup.sh)"; \
    LL_REQUIRE_DATA(colin());                                                           \
    LL_REQUIRE_DATA(chris());                                                           \
  } while (0)

// The Local test's output (a fixed place, so that the later tests find it).
fs::path localRun() { return fs::path(LAYERLENS_TEST_TMP_DIR) / "bids_workflow_local"; }

// Every good scan's derivatives against the Local run's (which equal `layerlens mri`'s).
void expectSameAsLocal(const fs::path& ds, const fs::path& out) {
  if (!fs::exists(localRun() / "out" / bids::kPipelineName / "group_volumes.tsv")) {
    ADD_FAILURE() << "no Local run to compare with in " << localRun() << " (run BidsWorkflow.Local first)";
    return;
  }
  expectSameDerivatives(ds, localRun() / "out", out);
}

void expectFailedSubjectReported(const fs::path& out, const std::string& log) {
  // The reader's message, in the job's output and in the group table.
  EXPECT_NE(log.find("sub-04_T1w.nii.gz"), std::string::npos) << log;
  auto status = groupStatus(out);
  EXPECT_EQ(status[kBrokenScan], "failed");
  for (const auto& [rel, src] : goodScans()) EXPECT_EQ(status[rel], "done") << rel;
  const std::string tsv = readText(out / bids::kPipelineName / "group_volumes.tsv");
  const std::string error = readText(out / bids::kPipelineName / "logs/sub-04_T1w_error.txt");
  EXPECT_FALSE(error.empty());
  EXPECT_NE(log.find(error.substr(0, error.find('\n'))), std::string::npos) << "log lacks: " << error;
  EXPECT_NE(readText(out / bids::kPipelineName / "group_report.html").find("failed"), std::string::npos);
}

}  // namespace

TEST(BidsWorkflow, Local) {
  LL_REQUIRE_WORKFLOW();
  const fs::path dir = localRun();
  fs::remove_all(dir);
  fs::create_directories(dir / "work");
  const fs::path ds = makeDataset(dir), out = dir / "out";
  // --keep-going: the broken subject fails, the others finish; the workflow's exit says it failed.
  const auto r = test::runShell(snakemakeCommand(ds, out, dir / "work", "--cores 2 --keep-going") + " 2>&1");
  EXPECT_NE(r.code, 0) << r.out;
  expectFailedSubjectReported(out, r.out);
  checkDerivatives(ds, out);

  // The same voxels as `layerlens mri` on each subject's T1.
  const std::pair<const char*, const char*> files[] = {{"brain_mask.nii.gz", "desc-brain_mask.nii.gz"},
                                                       {"biascorr.nii.gz", "desc-preproc_T1w.nii.gz"},
                                                       {"seg.nii.gz", "dseg.nii.gz"},
                                                       {"pve_csf.nii.gz", "label-CSF_probseg.nii.gz"},
                                                       {"pve_gm.nii.gz", "label-GM_probseg.nii.gz"},
                                                       {"pve_wm.nii.gz", "label-WM_probseg.nii.gz"},
                                                       {"layers.nii.gz", "desc-layers_T1w.nii.gz"}};
  std::map<fs::path, fs::path> mriRuns;  // T1 -> `layerlens mri` output
  for (const auto& [rel, src] : goodScans()) {
    if (!mriRuns.count(src)) {
      const fs::path o = dir / ("mri_" + src.stem().stem().string());
      const auto m = test::runCli("mri " + src.string() + " -o " + o.string() + " --threads 2 --no-qc");
      ASSERT_EQ(m.code, 0) << m.out;
      mriRuns[src] = o;
    }
    const std::string anat = (out / bids::kPipelineName / fs::path(rel).parent_path()).string();
    const std::string prefix = bids::parseEntities(fs::path(rel).filename().string())->prefix();
    for (const auto& [mriName, bidsName] : files)
      EXPECT_TRUE(sameVoxels(io::readVolume(mriRuns[src] / mriName),
                             io::readVolume(fs::path(anat) / (prefix + "_" + bidsName))))
          << rel << ": " << bidsName;
  }
}

TEST(BidsWorkflow, Slurm) {
  LL_REQUIRE_WORKFLOW();
  if (geteuid() != 0) GTEST_SKIP() << "not root: slurmd cannot run jobs as their user";
  if (test::runShell("command -v slurmctld && command -v slurmd && command -v sbatch && command -v munged")
          .code != 0)
    GTEST_SKIP() << "Slurm or munge not installed (apt-get install slurm-wlm munge)";
  const fs::path dir = test::scratchDir();
  fs::create_directories(dir / "work");
  const fs::path ds = makeDataset(dir), out = dir / "out", cluster = dir / "cluster";
  const std::string script = (sourceDir() / "scripts/slurm_cluster.sh").string();
  const auto started = test::runShell(script + " start " + cluster.string() + " 2>&1");
  ASSERT_EQ(started.code, 0) << started.out;
  // Stops the cluster however the test ends.
  struct Stop {
    std::string cmd;
    ~Stop() { test::runShell(cmd); }
  } stop{script + " stop " + cluster.string()};
  // USER: Snakemake's Slurm executor asks sacct for the user's account by it.
  const auto r = test::runShell(
      "export SLURM_CONF=" + (cluster / "slurm.conf").string() + " USER=${USER:-$(id -un)} && " +
      snakemakeCommand(ds, out, dir / "work",
                       "--profile '" + (sourceDir() / "workflow/profiles/slurm").string() + "'") +
      " 2>&1");
  EXPECT_NE(r.code, 0) << r.out;  // the broken subject
  // The jobs ran through Slurm: Snakemake's executor says so, and their output is in its Slurm logs.
  EXPECT_NE(r.out.find("has been submitted with SLURM jobid"), std::string::npos) << r.out;
  const std::string logs = test::runShell("find '" + (dir / "work/.snakemake/slurm_logs").string() +
                                          "' -name '*.log' -exec cat {} +")
                               .out;
  expectFailedSubjectReported(out, r.out + logs);
  checkDerivatives(ds, out);
  expectSameAsLocal(ds, out);
}

TEST(BidsWorkflow, Resume) {
  LL_REQUIRE_WORKFLOW();
  const fs::path dir = test::scratchDir();
  fs::create_directories(dir / "work");
  const fs::path ds = makeDataset(dir), out = dir / "out";
  const fs::path logs = out / bids::kPipelineName / "logs";
  // One job at a time (2 cores, 2 threads a job); killed, with all it started, when the first
  // subject is done and the second is running.
  const std::string cmd = snakemakeCommand(ds, out, dir / "work", "--cores 2 --keep-going") + " > '" +
                          (dir / "first.log").string() + "' 2>&1";
  // setsid: its own session, so that the kill reaches snakemake and every job it started.
  const auto bg = test::runShell("setsid bash -c \"" + cmd + "\" > /dev/null 2>&1 < /dev/null & echo $!");
  const std::string sid = std::to_string(std::stol(bg.out));
  auto doneMarkers = [&] {
    int n = 0;
    for (const char* s : {"01", "02", "03"})
      n += fs::exists(logs / ("sub-" + std::string(s) + "_participant.done"));
    return n;
  };
  const auto t0 = std::chrono::steady_clock::now();
  while (doneMarkers() < 1 && std::chrono::steady_clock::now() - t0 < std::chrono::minutes(20))
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  std::this_thread::sleep_for(std::chrono::seconds(3));  // the next job is under way
  // Everything in the session (a job may sit in a process group of its own), until none is left.
  test::runShell("while pids=$(pgrep -s " + sid + "); do kill -9 $pids 2>/dev/null; sleep 0.2; done");
  const int doneBefore = doneMarkers();
  ASSERT_GE(doneBefore, 1) << readText(dir / "first.log");
  ASSERT_LT(doneBefore, 3) << "the run finished before it was killed; nothing to resume";
  std::map<fs::path, fs::file_time_type> finished;
  for (const auto& e : fs::directory_iterator(logs))
    if (e.path().extension() == ".done") finished[e.path()] = fs::last_write_time(e.path());
  // A killed writer's temporary (core/atomic_file.hpp's naming), as a kill mid-write leaves it;
  // its pid is above Linux's largest pid_max (4194304), so no live process can own it.
  const fs::path stale = out / bids::kPipelineName /
                         ("sub-02/anat/" + std::string(kTemporaryPrefix) + "4194305-123-sub-02_run-1_dseg.nii.gz");
  if (!fs::exists(logs / "sub-02_participant.done")) writeFile(stale, "partial");

  // A SIGKILLed snakemake leaves its lock: unlock, then rerun the incomplete jobs.
  const std::string again =
      snakemakeCommand(ds, out, dir / "work", "--cores 2 --keep-going --rerun-incomplete");
  ASSERT_EQ(test::runShell(snakemakeCommand(ds, out, dir / "work", "--unlock") + " 2>&1").code, 0);
  const auto r = test::runShell(again + " 2>&1");
  EXPECT_NE(r.code, 0) << r.out;  // the broken subject still fails
  for (const auto& [marker, time] : finished)
    EXPECT_EQ(fs::last_write_time(marker), time) << marker << " was redone";
  EXPECT_FALSE(fs::exists(stale));
  expectFailedSubjectReported(out, r.out);
  checkDerivatives(ds, out);
  expectSameAsLocal(ds, out);
}
