// Exits with a thread alive whose dynamic TLS block starts 16 bytes into a page: the case in which
// the sanitizer runtime of GCC 12 reads a bogus glibc-2.19 header and LeakSanitizer's tracer dies
// at exit (tests/lsan.supp says why the debug preset turns intercept_tls_get_addr off). It leaks
// one 1337-byte block on purpose: the ctest passes only on LeakSanitizer's report of that block,
// which proves the leak check ran and finished; it fails on the tracer's crash, and when the TLS
// block did not land 16 bytes into a page (then this run would not test the case).
#include <dlfcn.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <thread>

namespace {

// The leak the check must find. Not inlined, and the pointer only passes through a volatile, so
// neither the allocation nor a live copy of its address survives on main's stack.
[[gnu::noinline]] void leak_one_block() {
  char* volatile block = new char[1337];
  block[0] = 1;
  block = nullptr;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s LIBRARY\n", argv[0]);
    return 2;
  }
  leak_one_block();
  void* lib = dlopen(argv[1], RTLD_NOW);
  if (!lib) {
    std::fprintf(stderr, "dlopen: %s\n", dlerror());
    return 2;
  }
  using Touch = char* (*)();
  const auto touch = reinterpret_cast<Touch>(dlsym(lib, "furrow_dtls_touch"));
  if (!touch) return 2;
  static std::atomic<std::uintptr_t> address{0};
  // Detached and still running at exit: the tracer scans its stack and TLS. It only waits in
  // pause(), so it touches nothing while static objects are destroyed.
  std::thread([touch] {
    address = reinterpret_cast<std::uintptr_t>(touch());
    for (;;) pause();
  }).detach();
  while (address == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  const unsigned offset = static_cast<unsigned>(address % 4096);
  // stderr: unbuffered, so the line is there even when the tracer dies.
  std::fprintf(stderr, "dynamic TLS block at page offset %u\n", offset);
  if (offset != 16) {
    std::fprintf(stderr, "the block is not 16 bytes into a page: this run does not test the tracer\n");
    return 3;
  }
  return 0;  // LeakSanitizer's check runs now, with the thread alive
}
