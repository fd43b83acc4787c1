// Exits with a thread alive whose dynamic TLS block starts 16 bytes into a page: the case in which
// the sanitizer runtime of GCC 12 reads a bogus glibc-2.19 header and LeakSanitizer's tracer dies
// at exit (tests/lsan.supp says why the debug preset turns intercept_tls_get_addr off). Passes
// (exit 0) only when the leak check at exit survives; exit 3 when the block did not land there,
// so the test would not be testing the case.
#include <dlfcn.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <thread>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s LIBRARY\n", argv[0]);
    return 2;
  }
  void* lib = dlopen(argv[1], RTLD_NOW);
  if (!lib) {
    std::fprintf(stderr, "dlopen: %s\n", dlerror());
    return 2;
  }
  using Touch = char* (*)();
  const auto touch = reinterpret_cast<Touch>(dlsym(lib, "furrow_dtls_touch"));
  if (!touch) return 2;
  std::atomic<std::uintptr_t> address{0};
  // Detached and still running at exit: the tracer scans its stack and TLS.
  std::thread([&address, touch] {
    address = reinterpret_cast<std::uintptr_t>(touch());
    for (;;) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }).detach();
  while (address == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  const unsigned offset = static_cast<unsigned>(address % 4096);
  std::printf("dynamic TLS block at page offset %u\n", offset);
  if (offset != 16) {
    std::fprintf(stderr, "the block is not 16 bytes into a page: this run does not test the tracer\n");
    return 3;
  }
  return 0;  // LeakSanitizer's check runs now, with the thread alive
}
