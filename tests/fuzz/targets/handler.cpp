// The server's request path without sockets: raw bytes parsed as an HTTP request (Beast,
// the session's limits), admitted from the header, routed, and a localize job run against a
// test double of the map (decoding included; localization itself is not fuzzed). Every
// request gets a response; a 5xx other than 503 is a finding.

#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/http/parser.hpp>
#include <boost/beast/http/read.hpp>

#include "../fuzz_target.hpp"
#include "fake_maps.hpp"
#include "handler.hpp"

namespace http = boost::beast::http;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  adit::server::MapRegistry maps;
  maps.add(adit::test::fake_map("demo"));
  adit::server::Metrics metrics;
  const adit::server::Handler handler(maps, metrics, {});
  http::request_parser<adit::server::RequestBody> parser;
  parser.body_limit(1 << 20);
  parser.header_limit(16 * 1024);
  parser.eager(true);
  std::size_t used = 0;
  while (!parser.is_done() && used < size) {
    boost::beast::error_code ec;
    const std::size_t n = parser.put(boost::asio::buffer(data + used, size - used), ec);
    if (ec || n == 0) break;
    used += n;
  }
  if (!parser.is_done()) return 0;  // malformed or incomplete: the session answers these
  if (auto early = handler.check_header(parser.get())) {
    if (early->result_int() >= 500 && early->result_int() != 503) __builtin_trap();
    return 0;
  }
  adit::server::Routed routed = handler.route(parser.release());
  const adit::server::Response res = routed.response ? *routed.response : routed.job();
  if (res.result_int() >= 500 && res.result_int() != 503) __builtin_trap();
  return 0;
}
