// Plain-text helpers of the command line, free of gflags so that tests link
// them directly: the closest name to a misspelt flag, help text wrapped to a
// width, the terminal's width, and the study's progress line.
#ifndef RADARCAL_TOOLS_TEXT_UTIL_H_
#define RADARCAL_TOOLS_TEXT_UTIL_H_

#include <string>
#include <vector>

namespace radarcal::cli {

// Levenshtein distance (insertions, deletions, substitutions each 1).
int EditDistance(const std::string& a, const std::string& b);

// The candidate closest to `name` by edit distance, if it is close enough to
// be a misspelling (at most a third of the longer name's letters, and at most
// 3), or one that `name` is a prefix of; "" when none is.
std::string ClosestName(const std::string& name,
                        const std::vector<std::string>& candidates);

// `text` broken at spaces into lines of at most `width` columns (a word longer
// than that stands alone), each line prefixed by `indent`; joined by "\n",
// without a final one.
std::string WrapText(const std::string& text, int width,
                     const std::string& indent);

// The width of the terminal on file descriptor `fd` (TIOCGWINSZ), else the
// COLUMNS environment variable, else 80.
int TerminalColumns(int fd);

// One frame of the study's progress bar, at most `columns` characters wide
// (no carriage return or newline): "[####    ] done/total runs  R runs/s  ETA
// hh:mm:ss". The rate and ETA read "--" until a run has finished in this
// process (`first_done` runs were there when it started) and time has passed.
std::string ProgressBar(long done, long total, long first_done,
                        double elapsed_s, int columns);

}  // namespace radarcal::cli

#endif  // RADARCAL_TOOLS_TEXT_UTIL_H_
