// The localize options as JSON (multipart part `options`): HttpError is the refusal.

#include "../fuzz_target.hpp"
#include "problem.hpp"
#include "query.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    adit::server::LocalizeRequest request;
    adit::server::apply_options_json(adit::fuzz::text(data, size), request);
  } catch (const adit::server::HttpError&) {
  }
  return 0;
}
