// The documentation's links and the README's commands: every relative link and image in
// README.md and docs/**/*.md points at a file in the repository (and an anchor at a heading),
// every `layerlens` command quoted in README.md names a real subcommand and real options, every
// repository path quoted as code exists, and the README stays a front page (at most 12 KiB).
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "markdown_links.hpp"
#include "support/run_cli.hpp"
#include "support/test_data.hpp"

using namespace ll::test::docs;
namespace fs = std::filesystem;

namespace {

// The checkout whose docs are checked: $LAYERLENS_SOURCE_DIR, else the one this test was built from.
fs::path sourceRoot() {
  if (const char* e = std::getenv("LAYERLENS_SOURCE_DIR"); e && *e) return e;
  return LAYERLENS_SOURCE_DIR;
}

std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void writeText(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

std::string joinLines(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += "  " + x + "\n";
  return s;
}

}  // namespace

TEST(DocsChecker, GithubSlugs) {
  EXPECT_EQ(githubSlug("Quick start (fresh Debian 12, as root)"), "quick-start-fresh-debian-12-as-root");
  EXPECT_EQ(githubSlug("`layerlens info FILE|DIR ... [--json]`"), "layerlens-info-filedir----json");
  EXPECT_EQ(githubSlug("Rescale (NIfTI `scl_slope`/`scl_inter`)"), "rescale-nifti-scl_slopescl_inter");
  EXPECT_EQ(githubSlug("Gestures — hand tracking → view"), "gestures--hand-tracking--view");
  EXPECT_EQ(githubSlug("See [the lens](lens.md) **now**"), "see-the-lens-now");
  EXPECT_EQ(githubSlug("x² in µm"), "x²-in-µm");
}

TEST(DocsChecker, ParsesLinksHeadingsAndCode) {
  const MarkdownFile md = parseMarkdown(
      "# Title\n"
      "Intro [a](a.md) and ![pic](img/p.png \"title\") and [![badge](b.png)](c.md#x).\n"
      "Not a link: `[no](code.md)`, and `layerlens info x.nii --json`.\n"
      "```sh\n"
      "[no](fenced.md)\n"
      "build/bin/layerlens render CT -o a.png | head  # comment\n"
      "```\n"
      "Setext heading\n"
      "--------------\n"
      "## Title\n"
      "[ref]: docs/ref.md\n"
      "<img src=\"h.png\"> <a name=\"here\"></a>\n");
  std::vector<std::string> targets;
  for (const auto& l : md.links) targets.push_back(l.target);
  EXPECT_EQ(targets,
            (std::vector<std::string>{"a.md", "img/p.png", "b.png", "c.md#x", "docs/ref.md", "h.png"}));
  EXPECT_EQ(md.anchors, (std::set<std::string>{"title", "setext-heading", "title-1", "here"}));
  const auto cmds = quotedCommands(md);
  ASSERT_EQ(cmds.size(), 2u);
  EXPECT_EQ(cmds[0].words, (std::vector<std::string>{"info", "x.nii", "--json"}));
  EXPECT_EQ(cmds[0].line, 3);
  EXPECT_EQ(cmds[1].words, (std::vector<std::string>{"render", "CT", "-o", "a.png"}));
  EXPECT_EQ(cmds[1].line, 6);
}

// A phantom checkout with known good and broken links: the checker must find exactly the broken ones.
TEST(DocsChecker, FindsExactlyTheBrokenLinks) {
  const fs::path root = ll::test::scratchDir() / "repo";
  writeText(root / "docs/images/x.png", "png");
  writeText(root / "docs/a.md",
            "# A\n## Second part\nBack to [the top](../README.md#layerlens) and [self](#a).\n");
  writeText(root / "README.md",
            "# LayerLens\n"
            "[a](docs/a.md) ![x](docs/images/x.png) [part](docs/a.md#second-part) [top](#layerlens)\n"
            "[gone](docs/missing.md) [bad anchor](docs/a.md#nope) [out](../outside.md)\n"
            "[web](https://example.org/x) [mail](mailto:a@b.c) `[code](nothere.md)` "
            "[![b](docs/images/x.png)](docs/a.md)\n"
            "[folder](docs/) [space](docs/images/x%2Epng)\n");
  const auto files = markdownFiles(root);
  EXPECT_EQ(files, (std::vector<std::string>{"README.md", "docs/a.md"}));
  const auto broken = brokenLinks(root, files);
  EXPECT_EQ(broken,
            (std::vector<std::string>{"README.md:3: docs/missing.md: no such file",
                                      "README.md:3: docs/a.md#nope: no heading with that anchor in docs/a.md",
                                      "README.md:3: ../outside.md: leaves the repository"}))
      << joinLines(broken);
}

TEST(Docs, EveryLinkAndImageResolves) {
  const fs::path root = sourceRoot();
  ASSERT_TRUE(fs::exists(root / "README.md")) << root;
  const auto files = markdownFiles(root);
  ASSERT_GE(files.size(), 10u) << "README.md and docs/*.md under " << root;
  const auto broken = brokenLinks(root, files);
  EXPECT_TRUE(broken.empty()) << broken.size() << " broken links in " << files.size() << " files:\n"
                              << joinLines(broken);
}

TEST(Docs, ReadmeIsAFrontPage) {
  const fs::path readme = sourceRoot() / "README.md";
  ASSERT_TRUE(fs::exists(readme));
  EXPECT_LE(fs::file_size(readme), 12u * 1024u) << "README.md is a front page; details belong in docs/";
  const MarkdownFile md = parseMarkdown(readText(readme));
  int images = 0, docsLinks = 0;
  for (const auto& l : md.links) {
    images += l.target.find("images/") != std::string::npos;
    docsLinks += l.target.rfind("docs/", 0) == 0 && l.target.find(".md") != std::string::npos;
  }
  EXPECT_GE(images, 1) << "a picture";
  EXPECT_GE(docsLinks, 10) << "links to the module docs";
}

// Every repository path quoted as code in README.md and docs/ (scripts/demo.sh, src/..., presets/...)
// exists. A name without an extension may be a build target named after its source
// (`fuzz/fuzz_inv3` for fuzz/fuzz_inv3.cpp).
TEST(Docs, QuotedRepositoryPathsExist) {
  const fs::path root = sourceRoot();
  static const std::regex repoPath(
      R"((?:^|[\s(=])(?:\./)?((?:scripts|docs|src|presets|tests|examples|bench|fuzz|cmake|\.ci)/[^\s'"`),;:|]*))");
  auto exists = [&](const fs::path& p) {
    if (fs::exists(root / p)) return true;
    if (p.has_extension() || !fs::is_directory(root / p.parent_path())) return false;
    for (const auto& e : fs::directory_iterator(root / p.parent_path()))
      if (e.path().stem() == p.filename()) return true;
    return false;
  };
  std::vector<std::string> missing;
  int checked = 0, inReadme = 0;
  for (const auto& file : markdownFiles(root)) {
    const MarkdownFile md = parseMarkdown(readText(root / file));
    for (const auto& c : md.code) {
      for (auto it = std::sregex_iterator(c.text.begin(), c.text.end(), repoPath);
           it != std::sregex_iterator(); ++it) {
        std::string p = (*it)[1].str();
        while (!p.empty() && (p.back() == '.' || p.back() == '\\')) p.pop_back();
        if (p.find_first_of("<>*${}") != std::string::npos) continue;  // a placeholder, not a path
        ++checked;
        inReadme += file == "README.md";
        if (!exists(p)) missing.push_back(file + ":" + std::to_string(c.line) + ": " + p);
      }
    }
  }
  EXPECT_GE(inReadme, 2) << "scripts/demo.sh and scripts/test.sh at least";
  EXPECT_GE(checked, 20);
  EXPECT_TRUE(missing.empty()) << joinLines(missing);
}

// Every `layerlens ...` command quoted in README.md: the subcommand (and sub-subcommand) exists
// and every option it uses is one that command's --help lists.
TEST(Docs, ReadmeCommandsUseRealSubcommandsAndOptions) {
  ASSERT_TRUE(fs::exists(ll::test::layerlensExe())) << ll::test::layerlensExe();
  const MarkdownFile md = parseMarkdown(readText(sourceRoot() / "README.md"));
  std::map<std::string, ll::test::CliResult> helps;
  auto help = [&](const std::string& cmd) -> const ll::test::CliResult& {
    auto it = helps.find(cmd);
    if (it == helps.end())
      it = helps.emplace(cmd, ll::test::runCli(cmd + (cmd.empty() ? "" : " ") + "--help")).first;
    return it->second;
  };
  // CLI11 lists a command's subcommands under "SUBCOMMANDS:" (one indented name a line).
  auto subcommands = [](const std::string& text) {
    std::set<std::string> names;
    std::istringstream in(text);
    bool inList = false;
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("SUBCOMMANDS:", 0) == 0 || line.rfind("Subcommands:", 0) == 0) {
        inList = true;
        continue;
      }
      if (inList && (line.empty() || line[0] != ' ')) inList = false;
      std::istringstream w(line);
      if (std::string name; inList && w >> name) names.insert(name);
    }
    return names;
  };
  auto listsOption = [](const std::string& text, const std::string& opt) {
    const std::regex re("(^|[\\s,\\[])" +
                        std::regex_replace(opt, std::regex(R"([.^$|()\[\]{}*+?\\-])"), R"(\$&)") +
                        "($|[\\s,=\\[])");
    return std::regex_search(text, re);
  };
  const std::string top = help("").out;
  ASSERT_EQ(help("").code, 0) << top;
  const auto topSubs = subcommands(top);
  ASSERT_GE(topSubs.size(), 10u) << top;
  std::vector<std::string> problems;
  int checked = 0;
  for (const auto& q : quotedCommands(md)) {
    const std::string where = "README.md:" + std::to_string(q.line) + ": layerlens";
    size_t i = 0;
    while (i < q.words.size() && q.words[i][0] == '-') {  // global options before the subcommand
      if (!listsOption(top, q.words[i])) problems.push_back(where + ": no global option " + q.words[i]);
      i += q.words[i] == "--threads" ? 2 : 1;
    }
    if (i >= q.words.size()) continue;
    std::string cmd = q.words[i++];
    // An upper-case word is a placeholder (`layerlens SUBCOMMAND --help`): only the options are checked.
    if (std::all_of(cmd.begin(), cmd.end(),
                    [](char c) { return std::isupper(static_cast<unsigned char>(c)) || c == '_'; })) {
      for (; i < q.words.size(); ++i)
        if (q.words[i][0] == '-' && !listsOption(top, q.words[i]))
          problems.push_back(where + " " + cmd + ": '" + q.words[i] + "' is not a global option");
      continue;
    }
    if (!topSubs.count(cmd)) {
      problems.push_back(where + ": no subcommand '" + cmd + "'");
      continue;
    }
    if (const auto subs = subcommands(help(cmd).out);
        !subs.empty() && i < q.words.size() && q.words[i][0] != '-') {
      if (!subs.count(q.words[i])) {
        problems.push_back(where + " " + cmd + ": no subcommand '" + q.words[i] + "'");
        continue;
      }
      cmd += " " + q.words[i++];
    }
    const auto& h = help(cmd);
    if (h.code != 0) {
      // The viewer is optional (-DLAYERLENS_VIEWER=OFF, the sanitizer build): `view` says so.
      if (cmd == "view" && h.out.find("was not built") != std::string::npos) continue;
      problems.push_back(where + " " + cmd + " --help: exit " + std::to_string(h.code) + ": " + h.out);
      continue;
    }
    ++checked;
    for (; i < q.words.size(); ++i) {
      std::string w = q.words[i];
      if (w.size() < 2 || w[0] != '-' || std::isdigit(static_cast<unsigned char>(w[1])) || w[1] == '.')
        continue;
      w = w.substr(0, w.find('='));
      if (!listsOption(h.out, w) && !listsOption(top, w))
        problems.push_back(where + " " + cmd + ": '" + w + "' is not in its --help");
    }
  }
  EXPECT_GE(checked, 10) << "one example per subcommand";
  EXPECT_TRUE(problems.empty()) << joinLines(problems);
}
