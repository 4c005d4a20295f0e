#pragma once
// Runs fn(chunk) for chunk in [0, chunks), in parallel when threads > 1. Callers give each
// chunk its own output slot and reduce in chunk order, so results never depend on `threads`.

#include <functional>

namespace adit::registration::detail {

/// threads <= 1: in order on the calling thread. Otherwise on TBB's shared workers (at most
/// `threads` chunks run at once), which stay alive between calls: an ICP step is too short
/// to pay for starting threads. The first exception a chunk throws reaches the caller.
void parallel_chunks(int chunks, int threads, const std::function<void(int)>& fn);

}  // namespace adit::registration::detail
