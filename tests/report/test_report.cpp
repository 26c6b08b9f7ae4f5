// ll::report pieces with numbers: the contact sheet's layout, the page's escaping, targets, the
// evaluation table, the evaluation data file (errors name the field; the installed file parses
// and names files that exist), and the TF fitted to a layered volume's bands.
#include <gtest/gtest.h>

#include <fstream>

#include "core/error.hpp"
#include "report/contact_sheet.hpp"
#include "report/eval_spec.hpp"
#include "report/eval_table.hpp"
#include "report/figure_page.hpp"
#include "report/figures.hpp"
#include "support/test_data.hpp"

using namespace ll;
using namespace ll::report;
namespace fs = std::filesystem;

TEST(ContactSheet, CellsOfTheLargestImageWithGaps) {
  const Rgba8 red{255, 0, 0, 255}, blue{0, 0, 255, 255}, white{255, 255, 255, 255};
  std::vector<std::vector<Image>> rows(2);
  rows[0].emplace_back(4, 3, red);
  rows[0].emplace_back(2, 5, blue);  // the tallest: cells are 4 x 5
  rows[1].emplace_back(4, 3, blue);
  const Image s = contactSheet(rows, {2, white});
  EXPECT_EQ(s.width(), 2 * 4 + 3 * 2);
  EXPECT_EQ(s.height(), 2 * 5 + 3 * 2);
  EXPECT_EQ(s.at(0, 0), white);
  EXPECT_EQ(s.at(2, 2), red);    // row 0, cell 0 starts at (gap, gap)
  EXPECT_EQ(s.at(5, 4), red);    // its last pixel
  EXPECT_EQ(s.at(5, 5), white);  // below a short image: background
  EXPECT_EQ(s.at(8, 2), blue);   // cell 1 at gap + 4 + gap
  EXPECT_EQ(s.at(9, 6), blue);
  EXPECT_EQ(s.at(10, 2), white);  // beyond the narrow image
  EXPECT_EQ(s.at(2, 9), blue);    // row 1 at gap + 5 + gap
  EXPECT_EQ(s.at(8, 9), white);   // row 1 has one cell
  EXPECT_EQ(contactSheet({}).width(), 0);
}

TEST(FigurePage, EscapesTextAndLinksEveryFigure) {
  EXPECT_EQ(htmlEscape(R"(a<b>&"c'd)"), "a&lt;b&gt;&amp;&quot;c&#39;d");
  FigurePage p;
  p.title = "T";
  p.heading = "H & co";
  p.lines = {"CT: /data/<ct>.nii", "MRI: m"};
  p.figures = {{"a.png", "Fig. a"}, {"b&c.png", "Fig. <b>"}};
  p.sheet = "sheet.png";
  const std::string h = figurePageHtml(p);
  EXPECT_NE(h.find("<title>T</title>"), std::string::npos);
  EXPECT_NE(h.find("<h1>H &amp; co</h1>"), std::string::npos);
  EXPECT_NE(h.find("<p>CT: /data/&lt;ct&gt;.nii<br>MRI: m</p>"), std::string::npos);
  EXPECT_NE(h.find(R"(<a href="a.png"><img src="a.png"></a><figcaption>Fig. a</figcaption>)"),
            std::string::npos);
  EXPECT_NE(h.find(R"(<a href="b&amp;c.png">)"), std::string::npos);
  EXPECT_NE(h.find("<figcaption>Fig. &lt;b&gt;</figcaption>"), std::string::npos);
  EXPECT_NE(h.find(R"(<a href="sheet.png">sheet.png</a>)"), std::string::npos);
  const fs::path out = test::scratchDir() / "index.html";
  writeFigurePage(p, out);
  std::ifstream f(out);
  std::stringstream ss;
  ss << f.rdbuf();
  EXPECT_EQ(ss.str(), h);
}

TEST(EvalTable, TargetsAndMarkdown) {
  const Target t = parseTarget(" >= 0.80 ", "f", "target");
  EXPECT_EQ(t.op, ">=");
  EXPECT_DOUBLE_EQ(t.value, 0.8);
  EXPECT_EQ(t.text(), ">= 0.80");
  EXPECT_TRUE(t.met(0.8));
  EXPECT_FALSE(t.met(0.7999));
  EXPECT_TRUE(parseTarget("<2", "f", "t").met(1.9));
  EXPECT_FALSE(parseTarget("<2", "f", "t").met(2));
  for (const char* bad : {"0.9", ">= ", "=> 1", ">= 1 x", "~ 1", ">= nan"})
    EXPECT_THROW(parseTarget(bad, "f", "t"), InputError) << bad;
  EvalTable tab;
  tab.add("dice", t, 0.91234, 4);
  tab.add("time (s)", Target{}, 1.5, 2);
  tab.info("note", "text");
  EXPECT_TRUE(tab.allTargetsMet());
  EXPECT_EQ(tab.markdown(),
            "| metric | target | measured | ok |\n|---|---|---|---|\n| dice | >= 0.80 | 0.9123 | yes |\n"
            "| time (s) | (report) | 1.50 |  |\n| note | - | text |  |\n");
  tab.add("wall", parseTarget("<= 60", "f", "t"), 61, 2);
  EXPECT_FALSE(tab.allTargetsMet());
  EXPECT_EQ(tab.rows.back().pass, 0);
}

namespace {

std::string specWith(const std::string& caseJson) {
  return R"({"format": "layerlens-eval/1", "suites": {"s": {"cases": [)" + caseJson + "]}}}";
}

// The field of the InputError parsing `text` throws ("(no error)" if none).
std::string errorField(const std::string& text) {
  try {
    parseEvalSpec(text, "spec.json");
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "spec.json");
    return e.field();
  }
  return "(no error)";
}

}  // namespace

TEST(EvalSpec, ParsesCasesRowsAndDefaults) {
  const EvalSpec s = parseEvalSpec(
      specWith(R"({"kind": "skullstrip", "title": "t", "files": {"head": "h.nii", "reference": "r.nii"},
                   "params": {"fill_holes": true}, "qc": "q.png",
                   "rows": [{"metric": "dice", "label": "L", "target": ">= 0.9", "digits": 3}, {"metric": "seconds", "label": "S"}]})"),
      "spec.json");
  ASSERT_EQ(s.suites.size(), 1u);
  EXPECT_EQ(s.all, std::vector<std::string>{"s"});
  EXPECT_EQ(s.names(), (std::vector<std::string>{"s", "all"}));
  const EvalCase& c = s.find("s")->cases.at(0);
  EXPECT_EQ(c.files.at("reference"), "r.nii");
  EXPECT_EQ(c.params.at("fill_holes"), 1.0);
  EXPECT_EQ(c.params.at("reference_threshold"), 0.5);  // the kind's default
  ASSERT_EQ(c.rows.size(), 2u);
  EXPECT_EQ(c.rows[0].digits, 3);
  EXPECT_EQ(c.rows[0].target.op, ">=");
  EXPECT_TRUE(c.rows[1].target.op.empty());
  EXPECT_EQ(c.rows[1].digits, 2);
  EXPECT_EQ(s.find("nope"), nullptr);
}

TEST(EvalSpec, MalformedFilesNameTheField) {
  const std::string ok =
      R"({"kind": "priors", "files": {"t1": "a", "gm": "b", "wm": "c"}, "rows": [{"metric": "dice_gm", "label": "x"}]})";
  EXPECT_EQ(errorField(specWith(ok)), "(no error)");
  EXPECT_EQ(errorField("{"), "");
  EXPECT_EQ(errorField(R"({"format": 1e99999})"), "") << "a number past double's range is malformed JSON";
  EXPECT_EQ(errorField(R"({"format": "layerlens-eval/2", "suites": {}})"), "format");
  EXPECT_EQ(errorField(R"({"format": "layerlens-eval/1", "suites": {}})"), "suites");
  EXPECT_EQ(errorField(R"({"format": "layerlens-eval/1", "suites": {"s": {"cases": []}}})"),
            "suites.s.cases");
  EXPECT_EQ(errorField(R"({"format": "layerlens-eval/1", "sweets": 1, "suites": {}})"), "sweets");
  EXPECT_EQ(errorField(specWith(R"({"kind": "magic", "files": {}, "rows": []})")), "suites.s.cases[0].kind");
  EXPECT_EQ(errorField(specWith(R"({"kind": "priors", "files": {"t1": "a", "gm": "b"}, "rows": []})")),
            "suites.s.cases[0].files.wm");
  EXPECT_EQ(errorField(
                specWith(R"({"kind": "priors", "files": {"t1": "/abs", "gm": "b", "wm": "c"}, "rows": []})")),
            "suites.s.cases[0].files.t1");
  EXPECT_EQ(errorField(specWith(
                R"({"kind": "priors", "files": {"t1": "a", "gm": "b", "wm": "c", "csf": "d"}, "rows": []})")),
            "suites.s.cases[0].files.csf");
  EXPECT_EQ(
      errorField(specWith(
          R"({"kind": "priors", "files": {"t1": "a", "gm": "b", "wm": "c"}, "params": {"prior_threshold": "x"}, "rows": []})")),
      "suites.s.cases[0].params.prior_threshold");
  EXPECT_EQ(
      errorField(specWith(
          R"({"kind": "priors", "files": {"t1": "a", "gm": "b", "wm": "c"}, "rows": [{"metric": "dice_csf", "label": "x"}]})")),
      "suites.s.cases[0].rows[0].metric");
  EXPECT_EQ(
      errorField(specWith(
          R"({"kind": "priors", "files": {"t1": "a", "gm": "b", "wm": "c"}, "rows": [{"metric": "dice_gm", "label": "x", "target": "big"}]})")),
      "suites.s.cases[0].rows[0].target");
  EXPECT_EQ(
      errorField(specWith(
          R"({"kind": "priors", "files": {"t1": "a", "gm": "b", "wm": "c"}, "rows": [{"metric": "dice_gm", "label": "x", "digits": 2.5}]})")),
      "suites.s.cases[0].rows[0].digits");
  EXPECT_EQ(
      errorField(specWith(
          R"({"kind": "pipeline", "files": {"head": "a"}, "rows": [{"metric": "load_average", "label": "x", "target": ">= 1"}]})")),
      "suites.s.cases[0].rows[0].target");  // a text takes no target
  EXPECT_EQ(
      errorField(specWith(
          R"({"kind": "skullstrip", "files": {"head": "a"}, "rows": [{"metric": "dice", "label": "x"}]})")),
      "suites.s.cases[0].rows[0].metric");  // needs files.reference
  EXPECT_EQ(
      errorField(specWith(
          R"({"kind": "segmentation", "files": {"brain": "a", "mask": "b", "seg": "c"}, "rows": [{"metric": "dice_pveseg_gm", "label": "x"}]})")),
      "suites.s.cases[0].rows[0].metric");  // needs files.pveseg
  EXPECT_EQ(
      errorField(specWith(
          R"({"kind": "priors", "files": {"t1": "a", "gm": "b", "wm": "c"}, "qc": "../q.png", "rows": []})")),
      "suites.s.cases[0].qc");
  EXPECT_EQ(
      errorField(R"({"format": "layerlens-eval/1", "suites": {"s": {"bias_methods": ["n5"], "cases": [)" +
                 ok + "]}}}"),
      "suites.s.bias_methods[0]");
  EXPECT_EQ(
      errorField(R"({"format": "layerlens-eval/1", "all": ["t"], "suites": {"s": {"cases": [)" + ok + "]}}}"),
      "all[0]");
}

// The data file the build tree carries (share/layerlens/eval/mri.json, as installed) parses, has
// the suites the docs name, and every file it names is in the shared data.
TEST(EvalSpec, TheShippedFileParsesAndNamesExistingData) {
  const fs::path spec = test::binDir() / ".." / "share" / "layerlens" / "eval" / "mri.json";
  ASSERT_TRUE(fs::exists(spec)) << spec;
  const EvalSpec s = readEvalSpec(spec);
  EXPECT_EQ(s.names(), (std::vector<std::string>{"skullstrip", "tissue", "bias", "speed", "all"}));
  EXPECT_EQ(s.all, (std::vector<std::string>{"skullstrip", "tissue", "speed"}));
  int targets = 0;
  for (const auto& suite : s.suites)
    for (const auto& c : suite.cases)
      for (const auto& r : c.rows) targets += !r.target.op.empty();
  EXPECT_EQ(targets, 7);  // extraction 2 + 1, tissue Dice 3, speed 1; the bias suite only reports
  const fs::path probe = test::dataPath("groundtruth");
  LL_REQUIRE_DATA(probe);
  for (const auto& suite : s.suites)
    for (const auto& c : suite.cases)
      for (const auto& [role, file] : c.files)
        EXPECT_TRUE(fs::exists(test::dataPath(file))) << suite.name << " " << role << " " << file;
}

