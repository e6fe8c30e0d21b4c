// Boost.Asio and Boost.Beast compiled once for the server and its tests (BOOST_*_SEPARATE_COMPILATION).
#include <boost/asio/impl/src.hpp>
#include <boost/beast/src.hpp>
