#include "server/http/listener.hpp"

#include <boost/asio/post.hpp>
#include <boost/asio/strand.hpp>

namespace nnm::http {

Listener::Listener(boost::asio::io_context& io, const boost::asio::ip::tcp::endpoint& endpoint,
                   std::shared_ptr<const HttpService> service)
    : io_(io), acceptor_(boost::asio::make_strand(io)), service_(std::move(service)) {
  acceptor_.open(endpoint.protocol());
  acceptor_.set_option(boost::asio::socket_base::reuse_address(true));
  acceptor_.bind(endpoint);
  acceptor_.listen(boost::asio::socket_base::max_listen_connections);
}

void Listener::run() {
  boost::asio::post(acceptor_.get_executor(), [self = shared_from_this()] { self->accept(); });
}

void Listener::stop() {
  boost::asio::post(acceptor_.get_executor(), [self = shared_from_this()] {
    boost::system::error_code ignored;
    self->acceptor_.close(ignored);
  });
}

void Listener::accept() {
  acceptor_.async_accept(boost::asio::make_strand(io_), [self = shared_from_this()](boost::system::error_code error,
                                                                                   boost::asio::ip::tcp::socket socket) {
    if (error == boost::asio::error::operation_aborted || !self->acceptor_.is_open()) return;
    if (!error) {
      boost::system::error_code ignored;
      socket.set_option(boost::asio::ip::tcp::no_delay(true), ignored);
      std::make_shared<HttpSession>(std::move(socket), self->service_)->run();
    }
    self->accept();
  });
}

}  // namespace nnm::http
