// SPDX-License-Identifier: MIT
// MappedFile and AssetFile. MappedFile maps the file with POSIX mmap; built with CTEX_NO_MMAP
// (runtime/CMakeLists.txt: the option, or no <sys/mman.h>) it reads the file into one malloc'd
// block instead, with only the C library, so the public headers never depend on POSIX.
#if !defined(CTEX_NO_MMAP)
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#endif

#include <cstdio>
#include <cstdlib>
#include <utility>

#include "ctex/asset.h"

namespace ctex {

MappedFile::~MappedFile() {
  Close();
}

MappedFile::MappedFile(MappedFile&& other) noexcept
    : data_(std::exchange(other.data_, nullptr)), size_(std::exchange(other.size_, 0)) {}

MappedFile& MappedFile::operator=(MappedFile&& other) noexcept {
  if (this != &other) {
    Close();
    data_ = std::exchange(other.data_, nullptr);
    size_ = std::exchange(other.size_, 0);
  }
  return *this;
}

#if !defined(CTEX_NO_MMAP)

void MappedFile::Close() {
  if (data_ != nullptr && size_ > 0) {
    munmap(const_cast<std::byte*>(data_), size_);
  }
  data_ = nullptr;
  size_ = 0;
}

Status MappedFile::Open(const char* path) {
  Close();
  if (path == nullptr) return Status(StatusCode::kInvalidArgument, "file path is null");
  const int fd = ::open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) return Status(StatusCode::kIoError, "cannot open the file");
  struct stat st;
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return Status(StatusCode::kIoError, "not a regular file");
  }
  if (st.st_size == 0) {
    ::close(fd);
    return Status();
  }
  void* p = mmap(nullptr, std::size_t(st.st_size), PROT_READ, MAP_PRIVATE, fd, 0);
  ::close(fd);
  if (p == MAP_FAILED) return Status(StatusCode::kIoError, "cannot memory-map the file");
  data_ = static_cast<const std::byte*>(p);
  size_ = std::size_t(st.st_size);
  return Status();
}

#else  // CTEX_NO_MMAP: read the whole file into memory.

void MappedFile::Close() {
  // malloc'd (never for an empty file, whose bytes stay null).
  std::free(const_cast<std::byte*>(data_));
  data_ = nullptr;
  size_ = 0;
}

Status MappedFile::Open(const char* path) {
  Close();
  if (path == nullptr) return Status(StatusCode::kInvalidArgument, "file path is null");
  std::FILE* file = std::fopen(path, "rb");
  if (file == nullptr) return Status(StatusCode::kIoError, "cannot open the file");
  // The size from seeking to the end; then one byte read first, because a directory opens and
  // seeks (glibc reports the largest long as its size) but fails to read.
  long size = -1;
  if (std::fseek(file, 0, SEEK_END) == 0) size = std::ftell(file);
  const bool rewound = size >= 0 && std::fseek(file, 0, SEEK_SET) == 0;
  const int first = rewound ? std::fgetc(file) : EOF;
  if (!rewound || std::ferror(file) || (first == EOF) != (size == 0)) {
    std::fclose(file);
    return Status(StatusCode::kIoError, "not a readable regular file");
  }
  if (size == 0) {
    std::fclose(file);
    return Status();
  }
  // malloc aligns for any scalar type: more than the 4 or 8 bytes an asset needs.
  auto* block = static_cast<unsigned char*>(std::malloc(std::size_t(size)));
  if (block == nullptr) {
    std::fclose(file);
    return Status(StatusCode::kIoError, "the file does not fit in memory");
  }
  block[0] = static_cast<unsigned char>(first);
  const std::size_t rest = std::size_t(size) - 1;
  // The bytes up to the size measured above (a file growing meanwhile is cut there).
  const bool complete = std::fread(block + 1, 1, rest, file) == rest && !std::ferror(file);
  std::fclose(file);
  if (!complete) {
    std::free(block);
    return Status(StatusCode::kIoError, "cannot read the file");
  }
  data_ = reinterpret_cast<const std::byte*>(block);
  size_ = std::size_t(size);
  return Status();
}

#endif  // CTEX_NO_MMAP

Status AssetFile::Open(const char* path, Verification verification) {
  Close();
  if (Status s = file_.Open(path); !s.IsOk()) return s;
  if (Status s = asset_.Open(file_.Bytes(), verification); !s.IsOk()) {
    file_.Close();
    return s;
  }
  return Status();
}

void AssetFile::Close() {
  asset_.Close();
  file_.Close();
}

}  // namespace ctex
