// Plain-text helpers of the command line (text_util.h).
#include "text_util.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>

namespace radarcal::cli {

int EditDistance(const std::string& a, const std::string& b) {
  std::vector<int> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    int diagonal = row[0];
    row[0] = static_cast<int>(i);
    for (size_t j = 1; j <= b.size(); ++j) {
      const int above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1,
                         diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string ClosestName(const std::string& name,
                        const std::vector<std::string>& candidates) {
  std::string best;
  int best_distance = 1 << 30;
  for (const std::string& c : candidates) {
    int d = EditDistance(name, c);
    const int limit =
        std::min<int>(3, static_cast<int>(std::max(name.size(), c.size())) / 3);
    const bool prefix = name.size() >= 3 && c.rfind(name, 0) == 0;
    if (d > limit && !prefix) continue;
    if (prefix) d = std::min(d, limit);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  return best;
}

std::string WrapText(const std::string& text, int width,
                     const std::string& indent) {
  std::istringstream words(text);
  std::string out, line, word;
  const size_t room = std::max<int>(1, width - static_cast<int>(indent.size()));
  while (words >> word) {
    if (!line.empty() && line.size() + 1 + word.size() > room) {
      out += (out.empty() ? "" : "\n") + indent + line;
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
  }
  if (!line.empty()) out += (out.empty() ? "" : "\n") + indent + line;
  return out;
}

int TerminalColumns(int fd) {
  winsize size{};
  if (ioctl(fd, TIOCGWINSZ, &size) == 0 && size.ws_col > 0) return size.ws_col;
  if (const char* columns = std::getenv("COLUMNS")) {
    const int n = std::atoi(columns);
    if (n > 0) return n;
  }
  return 80;
}

std::string ProgressBar(long done, long total, long first_done,
                        double elapsed_s, int columns) {
  const long finished_here = done - first_done;
  char counts[96];
  std::snprintf(counts, sizeof(counts), " %ld/%ld runs", done, total);
  std::string tail = counts;
  if (finished_here > 0 && elapsed_s > 0.0) {
    const double rate = finished_here / elapsed_s;
    const double eta = (total - done) / rate;
    char text[96];
    std::snprintf(text, sizeof(text), "  %.1f runs/s  ETA %02d:%02d:%02d", rate,
                  static_cast<int>(eta / 3600), static_cast<int>(eta / 60) % 60,
                  static_cast<int>(eta) % 60);
    tail += text;
  } else {
    tail += "  -- runs/s  ETA --:--:--";
  }
  // The bar takes what the numbers leave at their widest (all runs done, a
  // four-digit rate), so that it keeps its width from frame to frame: 10 to
  // 30 cells; on a terminal narrower than that the numbers alone, cut to fit.
  const std::string all = std::to_string(total);
  const int widest = static_cast<int>(
      std::max(tail.size(), (" " + all + "/" + all + " runs").size() +
                                std::strlen("  9999.9 runs/s  ETA 00:00:00")));
  const int room = columns - 1 - widest - 2;
  if (room < 10) return tail.substr(1, std::max(0, columns - 1));
  const int width = std::min(30, room);
  const int filled =
      total > 0 ? static_cast<int>(width * std::min(done, total) / total)
                : width;
  return "[" + std::string(filled, '#') + std::string(width - filled, ' ') +
         "]" + tail;
}

}  // namespace radarcal::cli
