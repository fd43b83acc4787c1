// A library with one 16-byte thread_local array: loaded with dlopen, glibc gives it a dynamic TLS
// block of its own, which ASan's allocator places 16 bytes into a page (see dtls_exit.cpp).
#include <cstring>

namespace {
thread_local char block[16];
}

extern "C" char* furrow_dtls_touch() {
  std::memset(block, 1, sizeof block);
  return block;
}
