// ll::bids on fake BIDS trees made in a scratch folder: entity parsing, discovery (sessions,
// runs, .bidsignore, filters), derivative names, dataset_description.json, robust z-scores and
// the group table. No pipeline runs here (tests/bids/test_bids_workflow.cpp does that).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "bids/dataset.hpp"
#include "bids/group.hpp"
#include "bids/participant.hpp"
#include "core/error.hpp"
#include "support/run_cli.hpp"
#include "support/test_data.hpp"

using namespace ll;
using namespace ll::bids;
namespace fs = std::filesystem;

namespace {

void touch(const fs::path& p, const std::string& text = "x") {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

fs::path fakeDataset() {
  const fs::path d = test::scratchDir() / "ds";
  touch(d / "dataset_description.json",
        R"({"Name": "Fake", "BIDSVersion": "1.8.0", "DatasetDOI": "doi:10.0/x"})");
  touch(d / "sub-01/anat/sub-01_T1w.nii.gz");
  touch(d / "sub-01/anat/sub-01_T1w.json");
  touch(d / "sub-01/anat/sub-01_T2w.nii.gz");
  touch(d / "sub-02/ses-a/anat/sub-02_ses-a_run-1_T1w.nii.gz");
  touch(d / "sub-02/ses-a/anat/sub-02_ses-a_run-2_T1w.nii");
  touch(d / "sub-02/ses-b/anat/sub-02_ses-b_acq-fast_T1w.nii.gz");
  touch(d / "sub-02/ses-b/func/sub-02_ses-b_task-rest_bold.nii.gz");
  touch(d / "sub-03/anat/sub-03_T1w.nii.gz");
  touch(d / "sub-03/anat/sub-03_run-9_T1w.nii.gz");
  touch(d / "sub-04/anat/sub-04_T1w.nii.gz");
  touch(d / "sub-05/anat/sub-05_T1w.nii.gz");
  touch(d / "derivatives/other/sub-01/anat/sub-01_T1w.nii.gz");
  touch(d / "sourcedata/sub-01_T1w.nii.gz");
  touch(d / ".bidsignore", "# comment\nsub-04/\n**/*_run-9_*\n/sub-05/anat/sub-05_T1w.nii.gz\n");
  return d;
}

std::vector<std::string> rels(const std::vector<T1wScan>& s) {
  std::vector<std::string> out;
  for (const auto& t : s) out.push_back(t.relPath);
  return out;
}

}  // namespace

TEST(BidsEntities, ParsesNamesAndRejectsOthers) {
  auto e = parseEntities("sub-01_ses-a_acq-mprage_run-2_T1w.nii.gz");
  ASSERT_TRUE(e);
  ASSERT_EQ(e->pairs.size(), 4u);
  EXPECT_EQ(e->get("sub"), "01");
  EXPECT_EQ(e->get("ses"), "a");
  EXPECT_EQ(e->get("run"), "2");
  EXPECT_EQ(e->get("echo"), "");
  EXPECT_EQ(e->suffix, "T1w");
  EXPECT_EQ(e->extension, ".nii.gz");
  EXPECT_EQ(e->prefix(), "sub-01_ses-a_acq-mprage_run-2");
  EXPECT_FALSE(parseEntities("ses-a_sub-01_T1w.nii.gz"));     // sub first
  EXPECT_FALSE(parseEntities("sub-01_run-1_run-2_T1w.nii"));  // repeated entity
  EXPECT_FALSE(parseEntities("sub-0_1_T1w.nii"));             // a part without '-'
  EXPECT_FALSE(parseEntities("sub-01_acq-a.b_T1w.nii"));      // '.' ends the stem: suffix missing
  EXPECT_FALSE(parseEntities("sub-01_ACQ-x_T1w.nii"));        // keys are lowercase
  EXPECT_FALSE(parseEntities("sub-01.nii.gz"));               // no suffix
  EXPECT_FALSE(parseEntities("sub-0$_T1w.nii.gz"));           // labels are alphanumeric
}

TEST(BidsIgnore, GitignoreStyleRules) {
  IgnoreRules r("# c\n\n*.tmp\nextra/\n/sub-01/anat/x.nii\n**/*_run-9_*\ndocs\n!docs/keep.txt\n");
  EXPECT_TRUE(r.ignored("a/b/c.tmp", false));
  EXPECT_TRUE(r.ignored("c.tmp", false));
  EXPECT_TRUE(r.ignored("extra", true));
  EXPECT_FALSE(r.ignored("extra", false));              // a file named like a folder rule
  EXPECT_TRUE(r.ignored("extra/sub/file.nii", false));  // below an ignored folder
  EXPECT_TRUE(r.ignored("sub-01/anat/x.nii", false));
  EXPECT_FALSE(r.ignored("sub-02/sub-01/anat/x.nii", false));  // anchored at the root
  EXPECT_TRUE(r.ignored("sub-03/anat/sub-03_run-9_T1w.nii.gz", false));
  EXPECT_TRUE(r.ignored("docs/other.txt", false));
  EXPECT_FALSE(IgnoreRules("").ignored("anything", false));
  EXPECT_FALSE(IgnoreRules("*.nii\n!keep.nii\n").ignored("a/keep.nii", false));  // last rule wins
}

TEST(BidsDiscovery, SessionsRunsAndBidsignore) {
  const fs::path d = fakeDataset();
  const auto all = findT1wScans(d);
  EXPECT_EQ(rels(all),
            (std::vector<std::string>{
                "sub-01/anat/sub-01_T1w.nii.gz", "sub-02/ses-a/anat/sub-02_ses-a_run-1_T1w.nii.gz",
                "sub-02/ses-a/anat/sub-02_ses-a_run-2_T1w.nii",
                "sub-02/ses-b/anat/sub-02_ses-b_acq-fast_T1w.nii.gz", "sub-03/anat/sub-03_T1w.nii.gz"}));
  EXPECT_EQ(all[1].subject(), "02");
  EXPECT_EQ(all[1].session(), "a");
  EXPECT_EQ(participantLabels(all), (std::vector<std::string>{"01", "02", "03"}));

  const auto two = findT1wScans(d, {{"sub-02"}, {"b"}});
  ASSERT_EQ(two.size(), 1u);
  EXPECT_EQ(two[0].entities.get("acq"), "fast");
  EXPECT_EQ(findT1wScans(d, {{"01", "03"}, {}}).size(), 2u);
  EXPECT_THROW(findT1wScans(d, {{"04"}, {}}), InputError);  // ignored subject
  EXPECT_THROW(findT1wScans(d, {{"99"}, {}}), InputError);
  EXPECT_THROW(findT1wScans(d, {{}, {"zz"}}), InputError);
}

TEST(BidsDiscovery, BadDatasetsAreInputErrors) {
  const fs::path d = test::scratchDir();
  EXPECT_THROW(findT1wScans(d / "nope"), InputError);
  try {
    findT1wScans(d);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "dataset_description.json");
  }
  touch(d / "dataset_description.json", "{}");
  EXPECT_THROW(findT1wScans(d), InputError);   // no scans
  touch(d / "sub-02/anat/sub-01_T1w.nii.gz");  // name disagrees with its folder
  try {
    findT1wScans(d);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "entities");
  }
}

TEST(BidsDerivatives, NamesFollowTheSourceEntities) {
  const Entities e = *parseEntities("sub-01_ses-a_run-2_T1w.nii.gz");
  EXPECT_EQ(derivativeName(e, "", "brain", "mask", ".nii.gz"), "sub-01_ses-a_run-2_desc-brain_mask.nii.gz");
  EXPECT_EQ(derivativeName(e, "GM", "", "probseg", ".nii.gz"), "sub-01_ses-a_run-2_label-GM_probseg.nii.gz");
  EXPECT_EQ(derivativeName(e, "", "", "dseg", ".nii.gz"), "sub-01_ses-a_run-2_dseg.nii.gz");

  const T1wScan scan{"/x/sub-01_ses-a_run-2_T1w.nii.gz", "sub-01/ses-a/anat/sub-01_ses-a_run-2_T1w.nii.gz",
                     e};
  const auto outs = scanOutputs(scan);
  ASSERT_EQ(outs.size(), 15u);  // 7 images, 7 sidecars, the QC picture
  std::vector<std::string> paths;
  for (const auto& o : outs) paths.push_back(o.relPath);
  const std::string anat = "sub-01/ses-a/anat/sub-01_ses-a_run-2_";
  for (const std::string want : {"desc-brain_mask.nii.gz", "desc-brain_mask.json", "desc-preproc_T1w.nii.gz",
                                 "dseg.nii.gz", "label-CSF_probseg.nii.gz", "label-WM_probseg.json",
                                 "desc-layers_T1w.nii.gz", "desc-layers_T1w.json"})
    EXPECT_NE(std::find(paths.begin(), paths.end(), anat + want), paths.end()) << want;
  EXPECT_EQ(outs.back().relPath, "sub-01/figures/sub-01_ses-a_run-2_desc-qc_T1w.png");
  // Every derivative name parses back as BIDS with the source's entities first.
  for (const auto& p : paths) {
    auto d = parseEntities(fs::path(p).filename().string());
    ASSERT_TRUE(d) << p;
    EXPECT_EQ(d->prefix().rfind("sub-01_ses-a_run-2", 0), 0u) << p;
  }
  EXPECT_EQ(errorRecord("/o/layerlens", scan),
            fs::path("/o/layerlens/logs/sub-01_ses-a_run-2_T1w_error.txt"));
}

TEST(BidsDerivatives, DatasetDescriptionAndDsegTable) {
  const fs::path d = fakeDataset();
  const auto j = nlohmann::json::parse(derivativeDescription(d));
  EXPECT_EQ(j["DatasetType"], "derivative");
  EXPECT_EQ(j["BIDSVersion"], "1.8.0");
  EXPECT_EQ(j["GeneratedBy"][0]["Name"], "layerlens");
  EXPECT_FALSE(j["GeneratedBy"][0]["Version"].get<std::string>().empty());
  EXPECT_EQ(j["Name"], "LayerLens tissue layers of Fake");
  EXPECT_EQ(j["SourceDatasets"][0]["DOI"], "doi:10.0/x");
  EXPECT_EQ(j["SourceDatasets"][0]["URL"], "file://" + fs::absolute(d).lexically_normal().string());
  EXPECT_EQ(j["DatasetLinks"]["raw"], j["SourceDatasets"][0]["URL"]);
  touch(d / "dataset_description.json", "{ not json");
  EXPECT_THROW(derivativeDescription(d), InputError);

  const std::string tsv = dsegTsv();
  EXPECT_EQ(tsv.substr(0, tsv.find('\n')), "index\tname\tabbreviation\tcolor");
  EXPECT_NE(tsv.find("\n2\tGray matter\tGM\t#"), std::string::npos);
  EXPECT_EQ(std::count(tsv.begin(), tsv.end(), '\n'), 4);
}

TEST(BidsGroup, RobustZScores) {
  // median 10, |dev| = {0, 1, 1, 2, 90}: MAD 1, scale 1.4826.
  const auto z = robustZ({10, 11, 9, 8, 100});
  ASSERT_TRUE(z[0] && z[4]);
  EXPECT_DOUBLE_EQ(*z[0], 0.0);
  EXPECT_NEAR(*z[1], 1 / 1.4826, 1e-12);
  EXPECT_NEAR(*z[3], -2 / 1.4826, 1e-12);
  EXPECT_NEAR(*z[4], 90 / 1.4826, 1e-9);
  // MAD 0 (three equal values of five): the mean absolute deviation stands in.
  const auto t = robustZ({5, 5, 5, 6, 9});
  EXPECT_NEAR(*t[4], 4 / (1.2533 * 5.0 / 5.0), 1e-12);
  for (auto v : robustZ({3, 3, 3})) EXPECT_DOUBLE_EQ(*v, 0.0);
  for (auto v : robustZ({1, 2})) EXPECT_FALSE(v);
}

TEST(BidsGroup, FailedAndMissingScansAndOutliers) {
  const fs::path d = test::scratchDir() / "ds";
  touch(d / "dataset_description.json", "{}");
  for (int i = 1; i <= 6; ++i)
    touch(d / ("sub-0" + std::to_string(i)) / "anat" / ("sub-0" + std::to_string(i) + "_T1w.nii.gz"));
  const auto scans = findT1wScans(d);
  const fs::path out = test::scratchDir() / "out";
  const fs::path root = out / kPipelineName;
  // sub-01..04 done (sub-04 with a huge GM), sub-05 failed, sub-06 not run.
  const double gm[] = {700, 710, 690, 1400};
  for (int i = 0; i < 4; ++i) {
    for (const auto& f : scanOutputs(scans[std::size_t(i)])) touch(root / f.relPath);
    for (const auto& f : scanOutputs(scans[std::size_t(i)]))
      if (f.kind == "layers.json")
        touch(root / f.relPath,
              nlohmann::json{{"segmentation", {{"pve_volume_ml", {300.0, gm[i], 500.0}}}}}.dump());
  }
  touch(errorRecord(root, scans[4]), "sub-05_T1w.nii.gz: not a NIfTI file\n");
  const auto rows = runGroup(d, out, scans);
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_EQ(rows[0].state, GroupRow::State::Done);
  EXPECT_DOUBLE_EQ(rows[0].tivMl, 1500.0);
  EXPECT_TRUE(rows[0].outliers.empty());
  EXPECT_EQ(rows[3].outliers, (std::vector<std::string>{"GM", "TIV"}));
  // median GM 705, MAD 10: z = 695 / 14.826
  EXPECT_NEAR(*rows[3].zGm, 695 / 14.826, 1e-9);
  EXPECT_EQ(rows[4].state, GroupRow::State::Failed);
  EXPECT_EQ(rows[4].message, "sub-05_T1w.nii.gz: not a NIfTI file");
  EXPECT_FALSE(rows[4].zGm);
  EXPECT_EQ(rows[5].state, GroupRow::State::Missing);

  std::ifstream tsvFile(root / "group_volumes.tsv");
  std::string header, line;
  std::getline(tsvFile, header);
  EXPECT_EQ(header.substr(0, 44), "participant_id\tsession_id\tscan\tstatus\tcsf_ml");
  int n = 0;
  std::string failedLine;
  while (std::getline(tsvFile, line)) {
    ++n;
    EXPECT_EQ(std::count(line.begin(), line.end(), '\t'), std::count(header.begin(), header.end(), '\t'))
        << line;
    if (line.rfind("sub-05", 0) == 0) failedLine = line;
  }
  EXPECT_EQ(n, 6);
  EXPECT_NE(failedLine.find("\tfailed\tn/a\t"), std::string::npos) << failedLine;
  EXPECT_NE(failedLine.find("not a NIfTI file"), std::string::npos);
  std::ifstream html(root / "group_report.html");
  std::string page((std::istreambuf_iterator<char>(html)), {});
  EXPECT_NE(page.find("sub-05/anat/sub-05_T1w.nii.gz</td><td>failed"), std::string::npos);
  EXPECT_NE(page.find("sub-01/figures/sub-01_desc-qc_T1w.png"), std::string::npos);
  EXPECT_NE(page.find("<tr class=\"marked\"><td>sub-04"), std::string::npos);
}

// Through the executable: bad input exits 2 with one error line; an unreadable T1 fails with the
// reader's message, leaves its error record and no image, and the group level lists it.
TEST(BidsCli, BadInputExit2AndUnreadableT1) {
  const fs::path d = test::scratchDir();
  auto r = test::runCli("bids " + (d / "nope").string() + " " + (d / "out").string() + " participant");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("expected a BIDS dataset folder"), std::string::npos) << r.out;
  r = test::runCli("bids " + d.string() + " " + (d / "out").string() + " everything");
  EXPECT_EQ(r.code, 2) << r.out;

  const fs::path ds = d / "ds";
  touch(ds / "dataset_description.json", R"({"Name": "x", "BIDSVersion": "1.8.0"})");
  touch(ds / "sub-07/anat/sub-07_T1w.nii.gz", "not an image");
  const std::string args = ds.string() + " " + (d / "out").string();
  r = test::runCli("-q bids " + args + " participant --list-participants");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out, "07\n");
  r = test::runCli("-q bids " + args + " participant --frac 1.5");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--frac"), std::string::npos) << r.out;
  {
    const fs::path bad = d / "bad_number";
    touch(bad / "dataset_description.json", R"({"Name": "x", "BIDSVersion": 1e99999})");
    touch(bad / "sub-01/anat/sub-01_T1w.nii.gz", "not an image");
    r = test::runCli("-q bids " + bad.string() + " " + (d / "out_bad").string() + " participant");
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find("malformed JSON"), std::string::npos) << r.out;
  }
  r = test::runCli("-q bids " + args + " participant --bias sideways");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--bias"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d / "out" / kPipelineName / "logs")) << "a bad option is not a failed scan";
  r = test::runCli("-q bids " + args + " participant --participant-label sub-07");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("sub-07_T1w.nii.gz: header: expected at least 348 bytes"), std::string::npos) << r.out;
  const fs::path root = d / "out" / kPipelineName;
  EXPECT_TRUE(fs::exists(root / "logs/sub-07_T1w_error.txt"));
  EXPECT_TRUE(fs::exists(root / "dataset_description.json"));
  EXPECT_FALSE(fs::exists(root / "sub-07/anat/sub-07_dseg.nii.gz"));
  r = test::runCli("-q bids " + args + " group");
  EXPECT_EQ(r.code, 0) << r.out;
  std::ifstream tsv(root / "group_volumes.tsv");
  std::string header, row;
  std::getline(tsv, header);
  std::getline(tsv, row);
  EXPECT_EQ(row.rfind("sub-07\tn/a\tsub-07/anat/sub-07_T1w.nii.gz\tfailed\t", 0), 0u) << row;
}
