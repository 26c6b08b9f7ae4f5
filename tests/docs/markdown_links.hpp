#pragma once
// A small checker for the repository's Markdown: relative links and images must point at files
// that exist inside the repository, anchors at headings that exist, and the `layerlens` commands
// quoted in README.md must name real subcommands and options.
//
// Written by hand rather than with a Markdown library: a library (Debian's cmark) would be a new
// build dependency for one test, and none computes GitHub's heading anchors. The subset handled
// here is what these files use: inline links and images (nested too), reference definitions,
// HTML src/href, ATX and setext headings, fenced and inline code.
#include <filesystem>
#include <set>
#include <string>
#include <vector>

namespace ll::test::docs {

// One link target found in a Markdown file (line is 1-based).
struct LinkRef {
  std::string target;
  int line = 0;
};

// A piece of code quoted in a Markdown file: a line of a fenced block or an inline code span.
struct CodeRef {
  std::string text;
  int line = 0;
};

struct MarkdownFile {
  std::vector<LinkRef> links;     // outside code
  std::vector<CodeRef> code;      // fenced lines and inline spans
  std::set<std::string> anchors;  // GitHub heading slugs (with -1, -2 for repeats) and explicit ids
};

// Parses Markdown text (no file access).
MarkdownFile parseMarkdown(const std::string& text);

// GitHub's anchor for a heading's text ("Quick start (Debian 12)" -> "quick-start-debian-12").
std::string githubSlug(const std::string& heading);

// Every broken relative link or image in `files` (paths relative to root), one line each:
// "docs/x.md:12: images/y.png: no such file". Links with a scheme (https:, mailto:) are not
// followed; a link that leaves the repository is broken.
std::vector<std::string> brokenLinks(const std::filesystem::path& root,
                                     const std::vector<std::string>& files);

// README.md and every docs/**/*.md under root, relative to root, sorted.
std::vector<std::string> markdownFiles(const std::filesystem::path& root);

// A `layerlens ...` command quoted in code: the words after the executable name, up to the end of
// the command (a pipe, `;`, `&&`, a redirection or a comment).
struct QuotedCommand {
  std::vector<std::string> words;
  int line = 0;
};
std::vector<QuotedCommand> quotedCommands(const MarkdownFile& md);

}  // namespace ll::test::docs
