// A small static HTTP/1.1 file server for `stride serve`: GET and HEAD of files below one root
// folder, one request per connection ("Connection: close"), connections served concurrently. Meant
// for looking at run pages and reports on 127.0.0.1, not for the internet.
#pragma once

#include <atomic>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace stride::web {

/// The file (or folder) a request target names below `root` (a canonical folder): percent-decoded,
/// query and fragment dropped. nullopt when the target is malformed (not absolute, bad escape,
/// NUL) or leaves `root` (".." segments or symbolic links pointing outside).
std::optional<std::filesystem::path> resolve_request_path(const std::filesystem::path& root,
                                                          std::string_view target);

/// Content-Type for a file name by its extension (application/octet-stream if unknown).
std::string_view content_type(const std::filesystem::path& file);

/// The complete response (status line, headers, body unless HEAD) to one raw request head.
std::string http_response(const std::filesystem::path& root, std::string_view request_head);

class StaticServer {
 public:
  /// Binds and listens on host:port (port 0: any free port). Throws std::runtime_error.
  StaticServer(std::filesystem::path root, const std::string& host, int port);
  ~StaticServer();
  StaticServer(const StaticServer&) = delete;
  StaticServer& operator=(const StaticServer&) = delete;

  int port() const { return port_; }
  /// Serves until `stop` becomes true (checked at least every 200 ms), then waits for the
  /// connections in progress (each ends within a 5 s client timeout).
  void serve(const std::atomic<bool>& stop);

 private:
  void handle(int client);

  std::filesystem::path root_;
  int fd_ = -1;
  int port_ = 0;
};

}  // namespace stride::web
