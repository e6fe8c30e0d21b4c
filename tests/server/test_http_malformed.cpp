// Malformed HTTP over a raw TCP socket against an in-process listener: every case is answered with its status, a JSON
// error body and Connection: close, and then the connection is closed (before, most closed without an answer).
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "server/http/listener.hpp"
#include "server/http/static_files.hpp"
#include "tests/server/support/clients.hpp"
#include "tests/server/support/server_process.hpp"

namespace nnm::http {
namespace {

using tcp = boost::asio::ip::tcp;

// Short, so that the timeout tests are quick; the other cases send their bytes at once.
constexpr std::chrono::seconds kRequestTimeout{2};

// Sends the bytes on a new connection and reads the answer, then on until the server closes it (or 20 s pass).
test::HttpAnswer exchange(unsigned short port, const std::string& bytes) {
  return test::HttpClient(port).raw(bytes, test::RawRead::until_close, std::chrono::seconds(20));
}

class HttpMalformed : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    web_ = new std::filesystem::path(test::scratch_dir("http_malformed"));
    std::ofstream(*web_ / "index.html") << "<!doctype html><title>nnmlab</title>";
    auto service = std::make_shared<HttpService>();
    service->router.add(boost::beast::http::verb::post, "/api/echo",
                        [](const Request& request, const PathParams&) { return body_response(Status::ok, request.body(), "text/plain"); });
    service->router.set_fallback(static_files_handler(*web_));
    service->limits.request_timeout = kRequestTimeout;
    io_ = new boost::asio::io_context;
    listener_ = new std::shared_ptr<Listener>(std::make_shared<Listener>(*io_, tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), 0), service));
    (*listener_)->run();
    thread_ = new std::thread([] { io_->run(); });
  }
  static void TearDownTestSuite() {
    io_->stop();
    thread_->join();
    delete thread_;
    delete listener_;
    delete io_;
    delete web_;
  }
  static unsigned short port() { return (*listener_)->local_endpoint().port(); }

  // Asserts a refusal: the status, a JSON error with that code, Connection: close, and the connection closed.
  static void expect_refused(const std::string& request, int status, const std::string& code) {
    const test::HttpAnswer answer = exchange(port(), request);
    EXPECT_EQ(answer.status, status) << request.substr(0, 120);
    EXPECT_EQ(answer.header("content-type"), "application/json");
    EXPECT_EQ(answer.header("connection"), "close");
    const nlohmann::json body = nlohmann::json::parse(answer.body, nullptr, false);
    const bool has_error = body.is_object() && body.contains("error");
    EXPECT_EQ(has_error ? body["error"].value("code", std::string()) : std::string(), code) << answer.body;
    EXPECT_TRUE(answer.closed);
  }

  static inline std::filesystem::path* web_ = nullptr;
  static inline boost::asio::io_context* io_ = nullptr;
  static inline std::shared_ptr<Listener>* listener_ = nullptr;
  static inline std::thread* thread_ = nullptr;
};

const std::string kPost = "POST /api/echo HTTP/1.1\r\nHost: x\r\n";

TEST_F(HttpMalformed, AWellFormedRequestIsServed) {
  const test::HttpAnswer answer = exchange(port(), kPost + "Content-Length: 5\r\nConnection: close\r\n\r\nhello");
  EXPECT_EQ(answer.status, 200);
  EXPECT_EQ(answer.body, "hello");
}

// A request begun but not whole when its time is up is answered 408 (before, the stream's timer closed the socket
// without a word); a connection that sent nothing is closed.
TEST_F(HttpMalformed, ARequestNotWholeInTimeIs408AndAnIdleConnectionClosesQuietly) {
  expect_refused(kPost + "Content-Length: 10\r\n\r\nhel", 408, "request_timeout");
  expect_refused(kPost + "Content-Le", 408, "request_timeout");
  expect_refused("POST /api/ec", 408, "request_timeout");
  const test::HttpAnswer answer = exchange(port(), kPost + "Content-Length: 10\r\n\r\nhel");
  EXPECT_NE(answer.body.find("within 2 s"), std::string::npos) << answer.body;
  try {
    exchange(port(), "");
    ADD_FAILURE() << "an idle connection was answered";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("end of stream"), std::string::npos) << e.what();
  }
}

TEST_F(HttpMalformed, ContentLengthWithTransferEncodingIs400) {
  expect_refused(kPost + "Content-Length: 5\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n\r\n", 400, "malformed_request");
  expect_refused(kPost + "Transfer-Encoding: chunked\r\nContent-Length: 5\r\n\r\n0\r\n\r\n", 400, "malformed_request");
  // Beast takes these two; HTTP/1.1 does not (RFC 9112 6.3).
  expect_refused(kPost + "Transfer-Encoding: gzip\r\nContent-Length: 5\r\n\r\nhello", 400, "malformed_request");
  expect_refused(kPost + "Transfer-Encoding: gzip\r\n\r\nhello", 400, "malformed_request");
}

TEST_F(HttpMalformed, BadContentLengthsAre400AndTooLargeOnes413) {
  expect_refused(kPost + "Content-Length: -1\r\n\r\n", 400, "malformed_request");
  expect_refused(kPost + "Content-Length: 99999999999999999999999\r\n\r\n", 400, "malformed_request");
  expect_refused(kPost + "Content-Length: 5\r\nContent-Length: 6\r\n\r\nhello!", 400, "malformed_request");
  // Repeated with one value: Beast takes it, we do not (a smuggling vector between proxies).
  expect_refused(kPost + "Content-Length: 5\r\nContent-Length: 5\r\n\r\nhello", 400, "malformed_request");
  expect_refused(kPost + "Content-Length: 5, 5\r\n\r\nhello", 400, "malformed_request");
  expect_refused(kPost + "Content-Length: 1000000000000\r\n\r\n", 413, "too_large");
}

TEST_F(HttpMalformed, HeadersOver8KiBAre431AndATargetOver8KiB414) {
  expect_refused(kPost + "X-Big: " + std::string(9000, 'a') + "\r\n\r\n", 431, "header_too_large");
  std::string fields;
  for (int i = 0; i < 10000; ++i) fields += "X-F: 1\r\n";
  expect_refused(kPost + fields + "\r\n", 431, "header_too_large");
  expect_refused("GET /" + std::string(9000, 'a') + " HTTP/1.1\r\nHost: x\r\n\r\n", 414, "target_too_long");
}

TEST_F(HttpMalformed, BrokenHeaderLinesAre400) {
  expect_refused(kPost + "NoColonHere\r\n\r\n", 400, "malformed_request");
  expect_refused(kPost + std::string("X-A: a\0b\r\n\r\n", 12), 400, "malformed_request");
  expect_refused(kPost + std::string("X-\0A: b\r\n\r\n", 11), 400, "malformed_request");
}

TEST_F(HttpMalformed, OtherHttpVersionsAre505) {
  expect_refused("GET / HTTP/2.0\r\nHost: x\r\n\r\n", 505, "http_version");
  expect_refused("PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n", 505, "http_version");
  expect_refused("GET / HTTP/1.1x\r\nHost: x\r\n\r\n", 400, "malformed_request");
}

TEST_F(HttpMalformed, BareLfLineEndingsAre400) {
  expect_refused("GET / HTTP/1.1\nHost: x\n\n", 400, "malformed_request");
  expect_refused("GET / HTTP/1.1\r\nHost: x\n\r\n", 400, "malformed_request");
}

TEST_F(HttpMalformed, HeadOfAStaticFileIsItsHeaderWithoutTheBody) {
  const test::HttpAnswer answer = exchange(port(), "HEAD /index.html HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(answer.status, 200);
  EXPECT_EQ(answer.header("content-length"), std::to_string(std::filesystem::file_size(*web_ / "index.html")));
  EXPECT_EQ(answer.header("content-type"), "text/html; charset=utf-8");
  EXPECT_EQ(answer.body, "");
  EXPECT_TRUE(answer.closed);
}

// An absolute-form target (what a proxy sends; RFC 9112 3.2.2: servers must accept it) is routed by its path.
TEST_F(HttpMalformed, AnAbsoluteFormTargetIsRoutedByItsPath) {
  const test::HttpAnswer answer = exchange(
      port(),
      "POST http://127.0.0.1:8080/api/echo HTTP/1.1\r\nHost: x\r\nContent-Length: 2\r\nConnection: close\r\n\r\nhi");
  EXPECT_EQ(answer.status, 200) << answer.body;
  EXPECT_EQ(answer.body, "hi");
}

}  // namespace
}  // namespace nnm::http
