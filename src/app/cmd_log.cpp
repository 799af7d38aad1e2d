// `stride log info|export-csv`: a run's log.mcap for users without Foxglove or ROS 2.
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/args.hpp"
#include "app/commands.hpp"
#include "log/mcap_flatten.hpp"
#include "log/mcap_reader.hpp"

namespace stride::app {
namespace {

namespace fs = std::filesystem;

int log_info(const LogArgs& args) {
  const std::string& path = args.log_file;
  const log::McapScan s = log::scan_mcap(path);
  std::printf("file:     %s (%.1f MB), profile '%s', written by '%s'\n", path.c_str(),
              static_cast<double>(s.file_size) / 1e6, s.profile.c_str(), s.library.c_str());
  if (s.complete) {
    std::printf("status:   complete (summary: %u chunk indexes, statistics %s)\n",
                s.summary_chunk_indexes, s.has_statistics ? "yes" : "no");
  } else {
    std::printf("status:   INCOMPLETE (%s); readable: %llu of %llu bytes\n", s.stopped.c_str(),
                static_cast<unsigned long long>(s.valid_bytes),
                static_cast<unsigned long long>(s.file_size));
  }
  const double t0 = static_cast<double>(s.start_time_ns) * 1e-9;
  const double t1 = static_cast<double>(s.end_time_ns) * 1e-9;
  std::printf("time:     %.6f .. %.6f s (%.3f s)\n", t0, t1, t1 - t0);
  std::string compression;
  for (const auto& c : s.compressions) compression += (compression.empty() ? "" : "+") + c;
  std::printf("messages: %llu in %u chunks (%.1f MB of records, %.1f MB stored, %s)\n",
              static_cast<unsigned long long>(s.message_count), s.chunk_count,
              static_cast<double>(s.chunk_bytes) / 1e6,
              static_cast<double>(s.stored_chunk_bytes) / 1e6,
              compression.empty() ? "uncompressed" : compression.c_str());
  std::printf("\n%-24s %-34s %10s %10s\n", "topic", "type", "messages", "rate_hz");
  for (const auto& [id, ch] : s.channels) {
    const auto sc = s.schemas.find(ch.schema_id);
    const auto n = s.message_counts.count(id) != 0 ? s.message_counts.at(id) : 0;
    const double rate = t1 > t0 && n > 1 ? static_cast<double>(n - 1) / (t1 - t0) : 0.0;
    std::printf("%-24s %-34s %10llu %10.1f\n", ch.topic.c_str(),
                sc != s.schemas.end() ? sc->second.name.c_str() : "(no schema)",
                static_cast<unsigned long long>(n), rate);
  }
  if (s.has_statistics && s.statistics_message_count != s.message_count) {
    std::printf("\nwarning: the statistics record says %llu messages\n",
                static_cast<unsigned long long>(s.statistics_message_count));
  }
  if (!s.problems.empty()) {
    std::fprintf(stderr, "\n%s: %zu problem(s):\n", path.c_str(), s.problems.size());
    for (const auto& p : s.problems) std::fprintf(stderr, "  %s\n", p.c_str());
    return 2;
  }
  return 0;
}

// "/stride/joint_command" -> "stride_joint_command.csv"
std::string csv_name(std::string topic) {
  while (!topic.empty() && topic.front() == '/') topic.erase(0, 1);
  for (char& c : topic) {
    if (c == '/') c = '_';
  }
  return (topic.empty() ? "topic" : topic) + ".csv";
}

int log_export_csv(const LogArgs& args) {
  const std::string& path = args.log_file;
  std::string out_dir = args.out_dir;
  const std::set<std::string>& topics = args.topics;
  if (out_dir.empty()) out_dir = (fs::path(path).parent_path() / "csv").string();

  // One pass (log::flatten_mcap): a topic's file is opened at its first message.
  using File = std::unique_ptr<std::FILE, int (*)(std::FILE*)>;
  std::map<std::string, File> files;  // by topic
  fs::create_directories(out_dir);
  const log::FlattenedLog flat = log::flatten_mcap(
      path, topics,
      [&](log::FlattenedTopic& t, std::uint64_t log_time_ns, const std::vector<std::string>& names,
          const std::vector<std::string>& values) {
        auto it = files.find(t.topic);
        if (it == files.end()) {
          const fs::path file = fs::path(out_dir) / csv_name(t.topic);
          File f(std::fopen(file.string().c_str(), "w"), &std::fclose);
          if (!f) throw std::runtime_error(file.string() + ": cannot open for writing");
          std::fputs("log_time_s", f.get());
          for (const auto& n : t.header) std::fprintf(f.get(), ",%s", n.c_str());
          std::fputc('\n', f.get());
          it = files.emplace(t.topic, std::move(f)).first;
        }
        std::FILE* f = it->second.get();
        std::fprintf(f, "%.9f", static_cast<double>(log_time_ns) * 1e-9);
        if (names == t.header) {
          for (const auto& v : values) std::fprintf(f, ",%s", v.c_str());
        } else {  // a message with other sequence lengths: fill by column name
          std::map<std::string, std::string> byname;
          for (std::size_t k = 0; k < names.size(); ++k) byname[names[k]] = values[k];
          for (const auto& h : t.header) std::fprintf(f, ",%s", byname[h].c_str());
        }
        std::fputc('\n', f);
      });
  const log::McapScan& scan = flat.scan;
  int rc = 0;
  std::set<std::string> seen;
  for (const auto& [id, ch] : scan.channels) {
    seen.insert(ch.topic);
    auto it = flat.topics.find(id);
    if (it == flat.topics.end()) continue;
    const log::FlattenedTopic& o = it->second;
    if (!o.error.empty()) {
      std::fprintf(stderr, "%s: %s: %s (not exported)\n", path.c_str(), ch.topic.c_str(),
                   o.error.c_str());
      rc = 2;
      continue;
    }
    std::printf("%-24s %8llu rows -> %s\n", ch.topic.c_str(),
                static_cast<unsigned long long>(o.rows),
                (fs::path(out_dir) / csv_name(ch.topic)).string().c_str());
    if (o.bad > 0) {
      std::fprintf(stderr, "%s: %s: %llu malformed messages skipped\n", path.c_str(),
                   ch.topic.c_str(), static_cast<unsigned long long>(o.bad));
      rc = 2;
    }
  }
  for (const auto& t : topics) {
    if (seen.count(t) == 0) {
      std::string known;
      for (const auto& s : seen) known += (known.empty() ? "" : ", ") + s;
      std::fprintf(stderr, "%s: no topic %s (topics: %s)\n", path.c_str(), t.c_str(),
                   known.c_str());
      rc = 2;
    }
  }
  if (!scan.complete) {
    std::fprintf(stderr, "%s: incomplete file (%s): exported what was readable\n", path.c_str(),
                 scan.stopped.c_str());
  }
  for (const auto& p : scan.problems) {
    std::fprintf(stderr, "%s: %s\n", path.c_str(), p.c_str());
    rc = 2;
  }
  return rc;
}

}  // namespace

int cmd_log(const std::vector<std::string>& args) {
  // A bad command line and --help go up to cli::run_stride, which answers both for every command.
  const LogArgs a = parse_log_args(args);
  try {
    return a.verb == "info" ? log_info(a) : log_export_csv(a);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stride log %s: %s\n", a.verb.c_str(), e.what());
    return 2;
  }
}

}  // namespace stride::app
