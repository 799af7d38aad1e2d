#include "web/http_server.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <thread>
#include <vector>

namespace stride::web {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kMaxHeadBytes = 16 * 1024;
constexpr int kClientTimeoutMs = 5000;
constexpr int kMaxConnections = 32;

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::optional<std::string> percent_decode(std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '%') {
      out += s[i];
      continue;
    }
    if (i + 2 >= s.size()) return std::nullopt;
    const int hi = hex_value(s[i + 1]), lo = hex_value(s[i + 2]);
    if (hi < 0 || lo < 0) return std::nullopt;
    out += static_cast<char>(hi * 16 + lo);
    i += 2;
  }
  return out;
}

bool is_within(const fs::path& root, const fs::path& p) {
  auto r = root.begin();
  auto q = p.begin();
  for (; r != root.end(); ++r, ++q) {
    if (r->empty()) continue;  // trailing separator of the root
    if (q == p.end() || *r != *q) return false;
  }
  return true;
}

std::string html_escape(std::string_view s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string status_response(int code, std::string_view reason, bool head) {
  const std::string body = std::to_string(code) + " " + std::string(reason) + "\n";
  std::string r = "HTTP/1.1 " + std::to_string(code) + " " + std::string(reason) +
                  "\r\nContent-Type: text/plain; charset=utf-8\r\nContent-Length: " +
                  std::to_string(body.size()) + "\r\nConnection: close\r\n";
  if (code == 405) r += "Allow: GET, HEAD\r\n";
  r += "\r\n";
  if (!head) r += body;
  return r;
}

std::string ok_response(std::string_view type, const std::string& body, bool head) {
  std::string r = "HTTP/1.1 200 OK\r\nContent-Type: " + std::string(type) +
                  "\r\nContent-Length: " + std::to_string(body.size()) +
                  "\r\nCache-Control: no-cache\r\nConnection: close\r\n\r\n";
  if (!head) r += body;
  return r;
}

std::string listing(const fs::path& dir, std::string_view url_path) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    names.push_back(e.path().filename().string() + (e.is_directory(ec) ? "/" : ""));
  }
  std::sort(names.begin(), names.end());
  std::string title = html_escape(url_path);
  std::string b = "<!doctype html><meta charset=\"utf-8\"><title>" + title + "</title><h1>" +
                  title + "</h1><ul>";
  if (url_path != "/") b += "<li><a href=\"../\">../</a></li>";
  for (const auto& n : names) {
    b += "<li><a href=\"" + html_escape(n) + "\">" + html_escape(n) + "</a></li>";
  }
  return b + "</ul>\n";
}

}  // namespace

std::optional<fs::path> resolve_request_path(const fs::path& root, std::string_view target) {
  target = target.substr(0, target.find_first_of("?#"));
  if (target.empty() || target[0] != '/') return std::nullopt;
  const auto decoded = percent_decode(target);
  if (!decoded || decoded->find('\0') != std::string::npos) return std::nullopt;
  fs::path rel;
  std::stringstream parts(decoded->substr(1));
  for (std::string seg; std::getline(parts, seg, '/');) {
    if (seg.empty() || seg == ".") continue;
    if (seg == "..") return std::nullopt;  // never climbs, not even back into the root
    rel /= seg;
  }
  std::error_code ec;
  const fs::path full = fs::weakly_canonical(root / rel, ec);
  if (ec || !is_within(root, full)) return std::nullopt;  // e.g. a symlink out of the root
  return full;
}

std::string_view content_type(const fs::path& file) {
  std::string ext = file.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  struct Type {
    std::string_view ext, type;
  };
  static constexpr Type kTypes[] = {
      {".html", "text/html; charset=utf-8"},
      {".htm", "text/html; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"},
      {".json", "application/json"},
      {".svg", "image/svg+xml"},
      {".png", "image/png"},
      {".jpg", "image/jpeg"},
      {".jpeg", "image/jpeg"},
      {".gif", "image/gif"},
      {".webp", "image/webp"},
      {".ico", "image/x-icon"},
      {".mp4", "video/mp4"},
      {".webm", "video/webm"},
      {".csv", "text/csv; charset=utf-8"},
      {".md", "text/markdown; charset=utf-8"},
      {".txt", "text/plain; charset=utf-8"},
      {".yaml", "text/yaml; charset=utf-8"},
      {".yml", "text/yaml; charset=utf-8"},
      {".pdf", "application/pdf"},
      {".wasm", "application/wasm"},
  };
  for (const auto& t : kTypes) {
    if (t.ext == ext) return t.type;
  }
  return "application/octet-stream";
}

std::string http_response(const fs::path& root, std::string_view head) {
  const auto eol = head.find("\r\n");
  const std::string_view line = head.substr(0, eol);
  const auto sp1 = line.find(' ');
  const auto sp2 = sp1 == std::string_view::npos ? sp1 : line.find(' ', sp1 + 1);
  if (sp2 == std::string_view::npos) return status_response(400, "Bad Request", false);
  const std::string_view method = line.substr(0, sp1);
  const std::string_view target = line.substr(sp1 + 1, sp2 - sp1 - 1);
  const std::string_view version = line.substr(sp2 + 1);
  if (!version.starts_with("HTTP/1.")) return status_response(400, "Bad Request", false);
  const bool head_only = method == "HEAD";
  if (method != "GET" && !head_only) return status_response(405, "Method Not Allowed", false);
  const auto path = resolve_request_path(root, target);
  if (!path) return status_response(404, "Not Found", head_only);
  std::error_code ec;
  if (fs::is_directory(*path, ec)) {
    const std::string_view url = target.substr(0, target.find_first_of("?#"));
    if (!url.ends_with("/")) {
      // Relative links inside a folder's index.html need the trailing slash.
      return "HTTP/1.1 301 Moved Permanently\r\nLocation: " + std::string(url) +
             "/\r\nContent-Length: 0\r\nConnection: close\r\n\r\n";
    }
    if (fs::is_regular_file(*path / "index.html", ec)) {
      std::ifstream in(*path / "index.html", std::ios::binary);
      std::stringstream s;
      s << in.rdbuf();
      return ok_response(content_type("index.html"), s.str(), head_only);
    }
    return ok_response("text/html; charset=utf-8", listing(*path, url), head_only);
  }
  if (!fs::is_regular_file(*path, ec)) return status_response(404, "Not Found", head_only);
  std::ifstream in(*path, std::ios::binary);
  if (!in) return status_response(403, "Forbidden", head_only);
  std::stringstream s;
  s << in.rdbuf();
  return ok_response(content_type(*path), s.str(), head_only);
}

StaticServer::StaticServer(fs::path root, const std::string& host, int port) {
  std::error_code ec;
  root_ = fs::canonical(root, ec);
  if (ec || !fs::is_directory(root_)) {
    throw std::runtime_error(root.string() + ": no such directory");
  }
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICHOST | AI_NUMERICSERV;
  addrinfo* res = nullptr;
  const std::string port_text = std::to_string(port);
  if (getaddrinfo(host.c_str(), port_text.c_str(), &hints, &res) != 0 || res == nullptr) {
    throw std::runtime_error("--host " + host + ": not a numeric IPv4/IPv6 address");
  }
  fd_ = socket(res->ai_family, res->ai_socktype | SOCK_CLOEXEC, res->ai_protocol);
  if (fd_ < 0) {
    freeaddrinfo(res);
    throw std::runtime_error(std::string("socket: ") + std::strerror(errno));
  }
  const int one = 1;
  setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  if (bind(fd_, res->ai_addr, res->ai_addrlen) != 0 || listen(fd_, 16) != 0) {
    const std::string why = std::strerror(errno);
    freeaddrinfo(res);
    close(fd_);
    fd_ = -1;
    throw std::runtime_error(host + ":" + port_text + ": cannot listen: " + why);
  }
  freeaddrinfo(res);
  sockaddr_storage addr{};
  socklen_t len = sizeof(addr);
  getsockname(fd_, reinterpret_cast<sockaddr*>(&addr), &len);
  port_ = addr.ss_family == AF_INET6 ? ntohs(reinterpret_cast<sockaddr_in6*>(&addr)->sin6_port)
                                     : ntohs(reinterpret_cast<sockaddr_in*>(&addr)->sin_port);
}

StaticServer::~StaticServer() {
  if (fd_ >= 0) close(fd_);
}

void StaticServer::serve(const std::atomic<bool>& stop) {
  // One short-lived thread per connection: a browser's speculative pre-connection that never
  // sends a request must not hold up the page's real requests for the client timeout.
  std::atomic<int> active{0};
  while (!stop.load()) {
    pollfd p{fd_, POLLIN, 0};
    const int n = poll(&p, 1, 200);
    if (n <= 0) continue;  // timeout or EINTR (Ctrl-C): check the flag
    const int client = accept4(fd_, nullptr, nullptr, SOCK_CLOEXEC);
    if (client < 0) continue;
    if (active.load() >= kMaxConnections) {
      close(client);
      continue;
    }
    ++active;
    std::thread([this, client, &active] {
      handle(client);
      close(client);
      --active;
    }).detach();
  }
  // Every handler ends within the client timeout; they use this object, so wait for them.
  while (active.load() > 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
}

void StaticServer::handle(int client) {
  // A client that sends nothing must not block the server for long.
  std::string head;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::milliseconds(kClientTimeoutMs);
  char buf[4096];
  while (head.find("\r\n\r\n") == std::string::npos) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                          deadline - std::chrono::steady_clock::now())
                          .count();
    if (left <= 0 || head.size() > kMaxHeadBytes) return;
    pollfd p{client, POLLIN, 0};
    if (poll(&p, 1, static_cast<int>(left)) <= 0) return;
    const ssize_t got = recv(client, buf, sizeof(buf), 0);
    if (got <= 0) return;
    head.append(buf, static_cast<std::size_t>(got));
  }
  const std::string response = http_response(root_, head);
  std::size_t sent = 0;
  while (sent < response.size()) {
    const ssize_t n = send(client, response.data() + sent, response.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) {
      if (n < 0 && errno == EINTR) continue;
      return;
    }
    sent += static_cast<std::size_t>(n);
  }
}

}  // namespace stride::web
