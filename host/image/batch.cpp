#include "host/image/batch.hpp"

#include <unistd.h>

#include <opencv2/core.hpp>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

#include "host/common/errors.hpp"
#include "host/common/input_file.hpp"

namespace lmhls::image {

std::vector<PairListItem> read_pair_list(const std::string& list) {
  check_input_path(list, "pairs list");  // missing, a directory, unreadable: each said as such
  std::ifstream in(list);
  if (!in) fail(ExitCode::kInputMissing, printable(list, 400) + ": cannot open for reading");
  const std::filesystem::path base = std::filesystem::path(list).parent_path();
  auto resolve = [&](const std::string& p) {
    const std::filesystem::path path(p);
    return (path.is_absolute() || base.empty()) ? p : (base / path).string();
  };
  std::vector<PairListItem> items;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    const std::size_t hash = text.find('#');
    if (hash != std::string::npos) text.resize(hash);
    std::istringstream fields(text);
    std::vector<std::string> tokens;
    for (std::string t; fields >> t;) tokens.push_back(t);
    if (tokens.empty()) continue;
    PairListItem item;
    item.line = line;
    if (tokens.size() != 2) {
      item.parse_error = printable(list, 400) + ":" + std::to_string(line) + ": expected two image paths, found " +
                         std::to_string(tokens.size()) + " fields";
    } else {
      item.image1 = resolve(tokens[0]);
      item.image2 = resolve(tokens[1]);
    }
    items.push_back(item);
  }
  if (items.empty()) fail(ExitCode::kInputMalformed, printable(list, 400) + ": no image pair listed");
  return items;
}

namespace {

std::string error_line(const PairListItem& item, std::size_t index, ExitCode code, const std::string& message) {
  nlohmann::json j;
  j["pair"] = index;
  j["line"] = item.line;
  if (item.parse_error.empty()) {
    j["image1"] = item.image1;
    j["image2"] = item.image2;
  }
  j["error"] = message;
  j["exit_code"] = static_cast<int>(code);
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);  // a path need not be UTF-8
}

}  // namespace

int run_batch(const std::string& list, int jobs, const PairOptions& options, std::ostream& out, std::ostream& progress) {
  const std::vector<PairListItem> items = read_pair_list(list);
  const int workers = std::max(1, std::min<int>(jobs > 0 ? jobs : int(std::thread::hardware_concurrency()),
                                                int(items.size())));
  // OpenCV parallelises SIFT internally; with several pairs in flight that would oversubscribe the cores.
  const int cv_threads = cv::getNumThreads();
  if (workers > 1) cv::setNumThreads(1);

  std::vector<std::optional<std::string>> lines(items.size());
  std::vector<char> failed(items.size(), 0);
  std::atomic<std::size_t> next{0};
  std::mutex lock;
  std::size_t printed = 0, done = 0, failures = 0;
  const bool tty = ::isatty(STDERR_FILENO) && &progress == &std::cerr;

  auto report = [&](std::size_t index, std::string line, bool bad) {
    std::lock_guard<std::mutex> guard(lock);
    lines[index] = std::move(line);
    failed[index] = bad;
    ++done;
    failures += bad;
    while (printed < lines.size() && lines[printed]) out << *lines[printed++] << "\n";
    out.flush();
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(kWidth * done / items.size());
    std::ostringstream bar;
    bar << "[" << std::string(filled, '#') << std::string(kWidth - filled, '.') << "] " << done << "/"
        << items.size() << " pairs, " << failures << " failed";
    std::lock_guard<std::mutex> quiet(stderr_lock());  // not while a decoder has stderr silenced
    if (tty)
      progress << "\r" << bar.str() << (done == items.size() ? "\n" : "") << std::flush;
    else
      progress << bar.str() << (bad ? "  (failed: pair " + std::to_string(index) + ")" : "") << "\n";
  };

  auto work = [&]() {
    for (std::size_t i; (i = next.fetch_add(1)) < items.size();) {
      const PairListItem& item = items[i];
      if (!item.parse_error.empty()) {
        report(i, error_line(item, i, ExitCode::kInputMalformed, item.parse_error), true);
        continue;
      }
      try {
        const PairResult r = run_pair(item.image1, item.image2, options);
        nlohmann::json j = pair_json(r);
        j["pair"] = i;
        j["line"] = item.line;
        // A degenerate pair has its result line, with the exit code a single run would give, and counts as
        // failed for the batch's exit code.
        const bool degenerate = !r.estimate.degenerate.empty();
        if (degenerate) j["exit_code"] = static_cast<int>(ExitCode::kDegenerate);
        report(i, j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), degenerate);
      } catch (const UserError& e) {
        report(i, error_line(item, i, e.code(), e.what()), true);
      } catch (const std::exception& e) {
        report(i, error_line(item, i, ExitCode::kKernelFailure, std::string("internal error: ") + e.what()), true);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < workers; ++k) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (workers > 1) cv::setNumThreads(cv_threads);
  return static_cast<int>(failures ? ExitCode::kPartialBatch : ExitCode::kOk);
}

}  // namespace lmhls::image
