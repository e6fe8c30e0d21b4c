#pragma once
// Accepts TCP connections and gives each an HttpSession on its own strand.
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <memory>

#include "server/http/http_session.hpp"

namespace nnm::http {

class Listener : public std::enable_shared_from_this<Listener> {
 public:
  // Binds and listens at once (throws boost::system::system_error when it cannot); port 0 picks a free one.
  Listener(boost::asio::io_context& io, const boost::asio::ip::tcp::endpoint& endpoint, std::shared_ptr<const HttpService> service);
  // The bound endpoint (the chosen port when 0 was asked for).
  boost::asio::ip::tcp::endpoint local_endpoint() const { return acceptor_.local_endpoint(); }
  void run();
  // Stops accepting; open connections continue. Thread-safe.
  void stop();

 private:
  void accept();
  boost::asio::io_context& io_;
  boost::asio::ip::tcp::acceptor acceptor_;
  std::shared_ptr<const HttpService> service_;
};

}  // namespace nnm::http
