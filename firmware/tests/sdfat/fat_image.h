// SPDX-License-Identifier: MIT
#pragma once
// Host support for the SD/FAT tests: a block device over an in-memory image that can "lose power"
// after k writes, and thin wrappers around dosfstools (mkfs.vfat, fsck.vfat) and mtools (mdir,
// mtype, mcopy) run on image files in a per-test temporary directory.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "block_device.h"

namespace sdtest {

namespace fs = std::filesystem;

/// Image in RAM as a BlockDevice (with prefix reads, never busy). writes_left < 0: unlimited;
/// otherwise writes beyond it fail (the card lost power), and so does everything after.
struct MemoryDevice {
  std::vector<uint8_t> image;
  long writes_left{-1};
  bool fail_reads{false};
  size_t reads{0};
  size_t writes{0};
  std::vector<uint32_t> write_lbas;
  std::function<void(uint32_t)> on_write;  // called after each accepted write

  explicit MemoryDevice(std::vector<uint8_t> img = {}) : image(std::move(img)) {}

  rover::sd::BlockDevice device() {
    rover::sd::BlockDevice d;
    d.context = this;
    d.read_block = &MemoryDevice::read;
    d.write_block = &MemoryDevice::write;
    d.read_prefix = &MemoryDevice::read_prefix;
    return d;
  }
  static bool read(void* ctx, uint32_t lba, uint8_t* block) {
    auto* self = static_cast<MemoryDevice*>(ctx);
    const size_t off = static_cast<size_t>(lba) * 512u;
    if (self->fail_reads || off + 512u > self->image.size()) return false;
    std::memcpy(block, self->image.data() + off, 512);
    ++self->reads;
    return true;
  }
  static bool read_prefix(void* ctx, uint32_t lba, uint8_t* block, uint16_t n) {
    auto* self = static_cast<MemoryDevice*>(ctx);
    const size_t off = static_cast<size_t>(lba) * 512u;
    if (self->fail_reads || off + 512u > self->image.size() || n > 512u) return false;
    std::memcpy(block, self->image.data() + off, n);
    ++self->reads;
    return true;
  }
  static bool write(void* ctx, uint32_t lba, const uint8_t* block) {
    auto* self = static_cast<MemoryDevice*>(ctx);
    const size_t off = static_cast<size_t>(lba) * 512u;
    if (self->writes_left == 0 || off + 512u > self->image.size()) return false;
    if (self->writes_left > 0) --self->writes_left;
    std::memcpy(self->image.data() + off, block, 512);
    ++self->writes;
    self->write_lbas.push_back(lba);
    if (self->on_write) self->on_write(lba);
    return true;
  }
};

/// Exit code and combined stdout/stderr of a shell command.
struct RunResult {
  int code{-1};
  std::string output;
};

inline RunResult run(const std::string& cmd) {
  RunResult r;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// Absolute path of a tool (PATH, then /usr/sbin and /sbin where mkfs/fsck live), or "".
inline std::string find_tool(const std::string& name) {
  std::string path = std::getenv("PATH") != nullptr ? std::getenv("PATH") : "";
  path += ":/usr/sbin:/sbin:/usr/bin:/bin";
  size_t start = 0;
  while (start <= path.size()) {
    const size_t end = path.find(':', start);
    const std::string dir = path.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (!dir.empty()) {
      const fs::path candidate = fs::path(dir) / name;
      if (access(candidate.c_str(), X_OK) == 0) return candidate.string();
    }
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return "";
}

/// The external tools; ok() is false when one is missing (tests then skip).
struct Tools {
  std::string mkfs = find_tool("mkfs.vfat");
  std::string fsck = find_tool("fsck.vfat");
  std::string mdir = find_tool("mdir");
  std::string mtype = find_tool("mtype");
  std::string mcopy = find_tool("mcopy");
  std::string mdel = find_tool("mdel");
  bool ok() const {
    return !mkfs.empty() && !fsck.empty() && !mdir.empty() && !mtype.empty() && !mcopy.empty() && !mdel.empty();
  }
  static const Tools& get() {
    static const Tools tools = [] {
      setenv("MTOOLS_SKIP_CHECK", "1", 1);  // images have no real disk geometry
      return Tools{};
    }();
    return tools;
  }
};

inline std::string quote(const std::string& s) { return "'" + s + "'"; }

/// Write an image to a file; only non-zero 4 KiB chunks are written (images are mostly empty).
inline void save_image(const std::vector<uint8_t>& img, const fs::path& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) return;
  if (ftruncate(fd, static_cast<off_t>(img.size())) != 0) {
    ::close(fd);
    return;
  }
  constexpr size_t kChunk = 4096;
  static const std::vector<uint8_t> zero(kChunk, 0);
  for (size_t off = 0; off < img.size(); off += kChunk) {
    const size_t n = std::min(kChunk, img.size() - off);
    if (std::memcmp(img.data() + off, zero.data(), n) == 0) continue;
    if (pwrite(fd, img.data() + off, n, static_cast<off_t>(off)) != static_cast<ssize_t>(n)) break;
  }
  ::close(fd);
}

inline std::vector<uint8_t> load_image(const fs::path& path) {
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec) return {};
  std::vector<uint8_t> img(static_cast<size_t>(size));
  std::ifstream in(path, std::ios::binary);
  in.read(reinterpret_cast<char*>(img.data()), static_cast<std::streamsize>(img.size()));
  if (!in) return {};
  return img;
}

/// A scratch directory per test, removed at the end.
class TempDir {
 public:
  TempDir() {
    static int counter = 0;
    // Images go to RAM (/dev/shm) unless TMPDIR says otherwise: the tools run thousands of times.
    fs::path base = fs::temp_directory_path();
    if (std::getenv("TMPDIR") == nullptr && access("/dev/shm", W_OK) == 0) base = "/dev/shm";
    _path = base / ("sdfat-" + std::to_string(getpid()) + "-" + std::to_string(counter++));
    fs::create_directories(_path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(_path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  fs::path file(const std::string& name) const { return _path / name; }

 private:
  fs::path _path;
};

/// mkfs.vfat -C into a new file of kib KiB with extra options, returned as an image.
inline std::vector<uint8_t> make_fat(const TempDir& dir, const std::string& options, unsigned kib) {
  const fs::path p = dir.file("mkfs.img");
  fs::remove(p);
  const RunResult r = run(Tools::get().mkfs + " -C " + options + " --invariant " + quote(p.string()) + " " +
                          std::to_string(kib));
  if (r.code != 0) return {};
  std::vector<uint8_t> img = load_image(p);
  fs::remove(p);
  return img;
}

/// MBR with one partition (type, first LBA, sector count) written into sector 0 of img.
inline void write_mbr(std::vector<uint8_t>& img, uint8_t type, uint32_t first_lba, uint32_t sectors) {
  std::memset(img.data(), 0, 512);
  uint8_t* e = img.data() + 446;
  e[0] = 0x00;
  e[1] = 0xFE; e[2] = 0xFF; e[3] = 0xFF;  // CHS: "use LBA"
  e[4] = type;
  e[5] = 0xFE; e[6] = 0xFF; e[7] = 0xFF;
  for (int i = 0; i < 4; ++i) {
    e[8 + i] = static_cast<uint8_t>(first_lba >> (8 * i));
    e[12 + i] = static_cast<uint8_t>(sectors >> (8 * i));
  }
  img[510] = 0x55;
  img[511] = 0xAA;
}

/// An image file that mtools/fsck look at: the whole image, or one partition (offset in bytes).
struct ImageFile {
  fs::path path;
  uint64_t offset{0};  // partition start [bytes], 0 for a superfloppy
  std::string mtools_image() const {
    return offset == 0 ? quote(path.string()) : quote(path.string() + "@@" + std::to_string(offset));
  }
};

/// Save img (or its partition at offset) where the tools can read it.
inline ImageFile export_image(const TempDir& dir, const std::vector<uint8_t>& img, uint64_t offset = 0,
                              const std::string& name = "card.img") {
  ImageFile f{dir.file(name), offset};
  save_image(img, f.path);
  return f;
}

/// The image saved once for several checks: mtools on file, fsck on fsck_path (the partition).
struct Exported {
  ImageFile file;
  fs::path fsck_path;
};

inline Exported export_for_checks(const TempDir& dir, const std::vector<uint8_t>& img, uint64_t offset = 0) {
  Exported e{export_image(dir, img, offset), {}};
  if (offset == 0) {
    e.fsck_path = e.file.path;
  } else {
    e.fsck_path = dir.file("fsck.img");
    save_image(std::vector<uint8_t>(img.begin() + static_cast<std::ptrdiff_t>(offset), img.end()), e.fsck_path);
  }
  return e;
}

inline RunResult fsck_file(const fs::path& p) { return run(Tools::get().fsck + " -n " + quote(p.string())); }

/// fsck.vfat -n on the volume (a partition is copied out first: fsck has no offset option).
inline RunResult fsck(const TempDir& dir, const std::vector<uint8_t>& img, uint64_t offset = 0) {
  const fs::path p = dir.file("fsck.img");
  if (offset == 0) {
    save_image(img, p);
  } else {
    save_image(std::vector<uint8_t>(img.begin() + static_cast<std::ptrdiff_t>(offset), img.end()), p);
  }
  return run(Tools::get().fsck + " -n " + quote(p.string()));
}

/// fsck.vfat -a (repair) on a copy of img, returned.
inline std::vector<uint8_t> fsck_repair(const TempDir& dir, const std::vector<uint8_t>& img) {
  const fs::path p = dir.file("repair.img");
  save_image(img, p);
  run(Tools::get().fsck + " -a " + quote(p.string()));
  return load_image(p);
}

inline RunResult mdir(const ImageFile& f) { return run(Tools::get().mdir + " -i " + f.mtools_image() + " ::"); }

/// mtype of one file: its bytes exactly (mtype does no conversion without -t).
inline RunResult mtype(const ImageFile& f, const std::string& name) {
  RunResult r;
  FILE* p = popen((Tools::get().mtype + " -i " + f.mtools_image() + " " + quote("::" + name) + " 2>/dev/null").c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// mcopy a host file with the given content to ::name.
inline bool mcopy_in(const TempDir& dir, const ImageFile& f, const std::string& name, const std::string& content) {
  const fs::path src = dir.file("mcopy.src");
  {
    std::ofstream out(src, std::ios::binary);
    out << content;
  }
  return run(Tools::get().mcopy + " -i " + f.mtools_image() + " " + quote(src.string()) + " ::" + quote(name)).code == 0;
}

inline bool mdel(const ImageFile& f, const std::string& name) {
  return run(Tools::get().mdel + " -i " + f.mtools_image() + " ::" + quote(name)).code == 0;
}

}  // namespace sdtest
