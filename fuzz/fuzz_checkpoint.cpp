// libFuzzer target: checkpoint decoding and World::load_state.
//
// Each input is used twice: (1) as a whole checkpoint file (decode_checkpoint, then the payload
// into World::load_state), (2) as a payload on its own, straight into World::load_state (a
// mutated payload inside a container almost never passes the CRC, so without this the fuzzer
// would hardly reach load_state).  decode_checkpoint may only throw CheckpointError and
// load_state only std::runtime_error; a loaded world must then be usable by the read-only
// accessors.
//
// Allocations made inside load_state are capped at kAllocCap (16 MiB, far above what any fuzz
// input can legitimately need): load_state used to resize each array to the length its prefix
// announced (up to 2^32 elements) before checking that the stream held that many bytes, so a
// ~400-byte input made it allocate and zero gigabytes (found by this target; fixed in 12bd3c9,
// arrays now grow as the bytes arrive).  The cap turns a regression into an immediate crash
// report instead of an out-of-memory run.
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

#include "engine/guards.h"
#include "engine/world.h"
#include "io/checkpoint.h"

namespace {

constexpr std::size_t kAllocCap = std::size_t{16} << 20;  // 16 MiB, inside load_state only
thread_local bool g_capped = false;

struct Capped {  // caps allocations while it lives
  Capped() { g_capped = true; }
  ~Capped() { g_capped = false; }
};

void* checked_alloc(std::size_t n) {
  if (g_capped && n > kAllocCap) throw std::bad_alloc();
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}

void load_world(std::string_view payload) {
  std::istringstream in{std::string(payload)};
  scarp::World w;
  try {
    const Capped cap;
    w.load_state(in);
  } catch (const std::bad_alloc&) {
    std::abort();  // a length in the input drove a huge allocation (see the note at the top)
  } catch (const std::runtime_error&) {
    return;
  }
  // a state load_state accepted must be consistent enough to read
  (void)w.state_hash();
  (void)w.diagnostics();
  (void)w.contacts();
  try {
    scarp::check_world(w, scarp::GuardLimits{}, "fuzz");
  } catch (const scarp::RunError&) {
  }
  // and must save and load again to the same state
  std::ostringstream out;
  w.save_state(out);
  std::istringstream in2(out.str());
  scarp::World w2;
  w2.load_state(in2);  // throws (an uncaught exception: a bug) if its own output is refused
  if (w2.state_hash() != w.state_hash() || w2.size() != w.size()) std::abort();
}

}  // namespace

// Allocation cap for the whole target (see the note at the top): every form of the global
// operator new and delete is replaced (a partial replacement would mix allocators), all on
// malloc, which the sanitizers still check.
namespace {
void* checked_aligned(std::size_t n, std::align_val_t a) {
  if (g_capped && n > kAllocCap) throw std::bad_alloc();
  const auto al = std::max(static_cast<std::size_t>(a), sizeof(void*));
  void* p = nullptr;
  if (::posix_memalign(&p, al, n ? n : 1) != 0) throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(std::size_t n) { return checked_alloc(n); }
void* operator new[](std::size_t n) { return checked_alloc(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return checked_alloc(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return checked_alloc(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new(std::size_t n, std::align_val_t a) { return checked_aligned(n, a); }
void* operator new[](std::size_t n, std::align_val_t a) { return checked_aligned(n, a); }
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  try {
    return checked_aligned(n, a);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  try {
    return checked_aligned(n, a);
  } catch (...) {
    return nullptr;
  }
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const std::string payload = scarp::decode_checkpoint(bytes, "fault", "fuzz.ckpt");
    if (scarp::encode_checkpoint("fault", payload) != bytes) std::abort();  // one encoding only
    load_world(payload);
  } catch (const scarp::CheckpointError& e) {
    if (std::string(e.what()).rfind("fuzz.ckpt: ", 0) != 0) std::abort();
  }
  load_world(bytes);
  // the container round-trips any payload
  if (scarp::decode_checkpoint(scarp::encode_checkpoint("fault", bytes), "fault") != bytes) std::abort();
  return 0;
}
