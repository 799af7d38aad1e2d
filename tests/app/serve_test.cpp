// `stride serve`'s file server: request-path resolution (no way out of the root folder),
// content types, responses, and an end-to-end GET over a real socket on 127.0.0.1.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "web/http_server.hpp"

namespace stride::web {
namespace {

namespace fs = std::filesystem;

class ServeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = fs::path(::testing::TempDir()) / "serve_test" /
            ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(base_);
    fs::create_directories(base_ / "root" / "run" / "report");
    std::ofstream(base_ / "secret.txt") << "outside";
    std::ofstream(base_ / "root" / "run" / "report" / "run.html") << "<p>page</p>";
    std::ofstream(base_ / "root" / "a b.txt") << "spaced";
    root_ = fs::canonical(base_ / "root");
  }
  fs::path base_, root_;
};

TEST_F(ServeTest, ResolvesFilesBelowTheRoot) {
  EXPECT_EQ(resolve_request_path(root_, "/run/report/run.html"),
            root_ / "run" / "report" / "run.html");
  EXPECT_EQ(resolve_request_path(root_, "/run/report/run.html?x=1#top"),
            root_ / "run" / "report" / "run.html");
  EXPECT_EQ(resolve_request_path(root_, "/a%20b.txt"), root_ / "a b.txt");
  EXPECT_EQ(resolve_request_path(root_, "/"), root_);
  EXPECT_EQ(resolve_request_path(root_, "//run/./report/"), root_ / "run" / "report");
}

TEST_F(ServeTest, RefusesPathsThatLeaveTheRoot) {
  EXPECT_FALSE(resolve_request_path(root_, "/../secret.txt"));
  EXPECT_FALSE(resolve_request_path(root_, "/run/../../secret.txt"));
  EXPECT_FALSE(resolve_request_path(root_, "/%2e%2e/secret.txt"));
  EXPECT_FALSE(resolve_request_path(root_, "/run/%2E%2E/%2E%2E/secret.txt"));
  EXPECT_FALSE(resolve_request_path(root_, "/..%2fsecret.txt"));
  EXPECT_FALSE(resolve_request_path(root_, "/run/.."));     // ".." is refused even inside
  EXPECT_FALSE(resolve_request_path(root_, "secret.txt"));  // not absolute
  EXPECT_FALSE(resolve_request_path(root_, "/a%2"));        // truncated escape
  EXPECT_FALSE(resolve_request_path(root_, "/a%zz"));       // bad escape
  EXPECT_FALSE(resolve_request_path(root_, "/a%00.txt"));   // NUL
  fs::create_symlink(base_ / "secret.txt", root_ / "link.txt");
  EXPECT_FALSE(resolve_request_path(root_, "/link.txt"));  // a symlink pointing outside
}

TEST(ContentType, ByExtension) {
  EXPECT_EQ(content_type("run.html"), "text/html; charset=utf-8");
  EXPECT_EQ(content_type("fig.SVG"), "image/svg+xml");
  EXPECT_EQ(content_type("fig.png"), "image/png");
  EXPECT_EQ(content_type("x.js"), "text/javascript; charset=utf-8");
  EXPECT_EQ(content_type("summary.json"), "application/json");
  EXPECT_EQ(content_type("cycles.csv"), "text/csv; charset=utf-8");
  EXPECT_EQ(content_type("blob.bin"), "application/octet-stream");
  EXPECT_EQ(content_type("Makefile"), "application/octet-stream");
}

TEST_F(ServeTest, Responses) {
  const std::string ok =
      http_response(root_, "GET /run/report/run.html HTTP/1.1\r\nHost: x\r\n\r\n");
  EXPECT_TRUE(ok.starts_with("HTTP/1.1 200 OK\r\n")) << ok;
  EXPECT_NE(ok.find("Content-Type: text/html; charset=utf-8\r\n"), std::string::npos);
  EXPECT_NE(ok.find("Content-Length: 11\r\n"), std::string::npos);
  EXPECT_TRUE(ok.ends_with("\r\n\r\n<p>page</p>"));

  const std::string head = http_response(root_, "HEAD /run/report/run.html HTTP/1.1\r\n\r\n");
  EXPECT_TRUE(head.starts_with("HTTP/1.1 200 OK\r\n"));
  EXPECT_NE(head.find("Content-Length: 11\r\n"), std::string::npos);
  EXPECT_TRUE(head.ends_with("\r\n\r\n"));  // no body

  EXPECT_TRUE(http_response(root_, "GET /nope.html HTTP/1.1\r\n\r\n").starts_with("HTTP/1.1 404"));
  EXPECT_TRUE(
      http_response(root_, "GET /../secret.txt HTTP/1.1\r\n\r\n").starts_with("HTTP/1.1 404"));
  const std::string post = http_response(root_, "POST /run/report/run.html HTTP/1.1\r\n\r\n");
  EXPECT_TRUE(post.starts_with("HTTP/1.1 405")) << post;
  EXPECT_NE(post.find("Allow: GET, HEAD\r\n"), std::string::npos);
  EXPECT_TRUE(http_response(root_, "garbage\r\n\r\n").starts_with("HTTP/1.1 400"));
  EXPECT_TRUE(http_response(root_, "GET / SPDY/3\r\n\r\n").starts_with("HTTP/1.1 400"));

  const std::string redirect = http_response(root_, "GET /run HTTP/1.1\r\n\r\n");
  EXPECT_TRUE(redirect.starts_with("HTTP/1.1 301")) << redirect;
  EXPECT_NE(redirect.find("Location: /run/\r\n"), std::string::npos);
  const std::string list = http_response(root_, "GET /run/ HTTP/1.1\r\n\r\n");
  EXPECT_TRUE(list.starts_with("HTTP/1.1 200 OK\r\n"));
  EXPECT_NE(list.find("<a href=\"report/\">report/</a>"), std::string::npos) << list;
}

std::string get(int port, const std::string& request) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
    close(fd);
    return "connect failed";
  }
  send(fd, request.data(), request.size(), 0);
  std::string out;
  char buf[4096];
  for (ssize_t n; (n = recv(fd, buf, sizeof(buf), 0)) > 0;) out.append(buf, n);
  close(fd);
  return out;
}

TEST_F(ServeTest, EndToEndGetOnLoopback) {
  StaticServer server(root_, "127.0.0.1", 0);
  ASSERT_GT(server.port(), 0);
  std::atomic<bool> stop{false};
  std::thread t([&] { server.serve(stop); });
  const std::string r1 =
      get(server.port(), "GET /run/report/run.html HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
  const std::string r2 = get(server.port(), "GET /missing HTTP/1.1\r\n\r\n");
  const std::string r3 = get(server.port(), "GET /%2e%2e/secret.txt HTTP/1.1\r\n\r\n");
  stop = true;
  t.join();
  EXPECT_TRUE(r1.starts_with("HTTP/1.1 200 OK\r\n")) << r1;
  EXPECT_TRUE(r1.ends_with("<p>page</p>")) << r1;
  EXPECT_TRUE(r2.starts_with("HTTP/1.1 404")) << r2;
  EXPECT_TRUE(r3.starts_with("HTTP/1.1 404")) << r3;
  EXPECT_EQ(r3.find("outside"), std::string::npos);
}

TEST_F(ServeTest, ASilentConnectionDoesNotHoldUpOthers) {
  StaticServer server(root_, "127.0.0.1", 0);
  std::atomic<bool> stop{false};
  std::thread t([&] { server.serve(stop); });
  // Like a browser's speculative pre-connection: connected, never sends a request.
  const int idle = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(server.port()));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(connect(idle, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)), 0);
  const auto t0 = std::chrono::steady_clock::now();
  const std::string r = get(server.port(), "GET /a%20b.txt HTTP/1.1\r\n\r\n");
  const double waited_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(r.ends_with("spaced")) << r;
  EXPECT_LT(waited_s, 2.5);  // served one at a time it would wait out the 5 s client timeout
  close(idle);
  stop = true;
  t.join();
}

TEST(StaticServer, RejectsBadHostAndFolder) {
  EXPECT_THROW(StaticServer(fs::temp_directory_path(), "localhost", 0), std::runtime_error);
  EXPECT_THROW(StaticServer("/no/such/folder", "127.0.0.1", 0), std::runtime_error);
}

}  // namespace
}  // namespace stride::web
