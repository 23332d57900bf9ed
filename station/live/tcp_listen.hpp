// The listening socket of a server stewartctl runs (the HMI's page, the Foxglove
// WebSocket): the address an operator names, and the acceptor bound to it. Header only,
// for the translation units that already include Boost.Asio.
#pragma once

#include <cstdint>
#include <string>

#include <boost/asio.hpp>

namespace stewart::station {

// `where` is "PORT" (on loopback) or "HOST:PORT", with localhost as 127.0.0.1 and port 0
// for any free one. False, with `error` naming `option` and what it wants, for anything
// else; `host` is the address as given (without the port).
inline bool parse_listen_address(const std::string& where, const std::string& option, boost::asio::ip::address& address,
                                 std::string& host, std::uint16_t& port, std::string& error) {
  const std::size_t colon = where.rfind(':');
  host = colon == std::string::npos ? "127.0.0.1" : where.substr(0, colon);
  const std::string digits = colon == std::string::npos ? where : where.substr(colon + 1);
  if (host == "localhost") host = "127.0.0.1";
  if (host.empty() || digits.empty() || digits.size() > 5 ||
      digits.find_first_not_of("0123456789") != std::string::npos || std::stol(digits) > 65535) {
    error = option + " wants PORT or HOST:PORT, got '" + where + "'";
    return false;
  }
  port = static_cast<std::uint16_t>(std::stol(digits));
  boost::system::error_code ec;
  address = boost::asio::ip::make_address(host, ec);
  if (ec) {
    error = option + ": '" + host + "' is not an IP address";
    return false;
  }
  return true;
}

// Opens, binds and listens (the address reusable at once, so a restart finds its port
// free). False with `error` naming `option` and `where` when any step fails.
inline bool listen_on(boost::asio::ip::tcp::acceptor& acceptor, const boost::asio::ip::tcp::endpoint& endpoint,
                      const std::string& option, const std::string& where, std::string& error) {
  boost::system::error_code ec;
  acceptor.open(endpoint.protocol(), ec);
  if (!ec) acceptor.set_option(boost::asio::socket_base::reuse_address(true), ec);
  if (!ec) acceptor.bind(endpoint, ec);
  if (!ec) acceptor.listen(boost::asio::socket_base::max_listen_connections, ec);
  if (ec) {
    error = option + ": cannot listen on " + where + ": " + ec.message();
    return false;
  }
  return true;
}

}  // namespace stewart::station
