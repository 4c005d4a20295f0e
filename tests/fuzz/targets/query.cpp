// A request target and its query (the localize options): HttpError is the refusal.

#include "query.hpp"
#include "../fuzz_target.hpp"
#include "problem.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto target = adit::server::parse_target(adit::fuzz::text(data, size));
    adit::server::LocalizeRequest request;
    adit::server::apply_query(target.query, request);
  } catch (const adit::server::HttpError&) {
  }
  return 0;
}
