#include "io/checkpoint.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <system_error>
#include <fmt/format.h>

#include "io/atomic_file.h"

namespace scarp {

namespace {

constexpr char kMagic[8] = {'S', 'C', 'A', 'R', 'P', 'C', 'K', 'P'};
constexpr std::size_t kFixed = 8 + 4 + 4 + 8 + 4;  // everything but the kind and the payload

// zlib's CRC-32 of `data`, continued from `c` (a checkpoint read in chunks)
std::uint32_t crc_of(std::string_view data, uLong c = crc32(0L, Z_NULL, 0)) {
  const auto* p = reinterpret_cast<const Bytef*>(data.data());
  std::size_t left = data.size();
  while (left > 0) {  // crc32 takes a uInt length
    const std::size_t n = left > (1u << 30) ? (1u << 30) : left;
    c = crc32(c, p, static_cast<uInt>(n));
    p += n;
    left -= n;
  }
  return static_cast<std::uint32_t>(c);
}

template <class T>
void put_le(std::string& out, T v) {
  for (std::size_t i = 0; i < sizeof(T); ++i)
    out.push_back(static_cast<char>(static_cast<unsigned char>((v >> (8 * i)) & 0xff)));
}

template <class T>
T get_le(std::string_view b, std::size_t at) {
  T v = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i)
    v |= static_cast<T>(static_cast<T>(static_cast<unsigned char>(b[at + i])) << (8 * i));
  return v;
}

// A kind for a message: printable ASCII only.
std::string printable(std::string_view s) {
  std::string out;
  for (unsigned char ch : s) {
    if (out.size() > kCheckpointMaxKind) break;
    out += (ch >= 0x20 && ch < 0x7f && ch != '\'') ? static_cast<char>(ch) : '?';
  }
  return out;
}

std::string hex32(std::uint32_t v) {
  return fmt::format("{:08x}", v);
}

[[noreturn]] void refuse(const std::string& name, const std::string& why) {
  throw CheckpointError(name + ": " + why);
}

[[noreturn]] void truncated(const std::string& name, std::size_t have, const char* part) {
  refuse(name, "truncated checkpoint (" + std::to_string(have) + " bytes, ends inside the " +
                   part + ")");
}

void sync_dir(const std::string& dir) {
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    (void)::fsync(fd);
    ::close(fd);
  }
}

bool exists(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0;
}

void default_warn(const std::string& msg) { std::cerr << "scarp: warning: " << msg << '\n'; }

}  // namespace

std::string encode_checkpoint(std::string_view kind, std::string_view payload,
                              std::uint32_t version) {
  if (kind.empty() || kind.size() > kCheckpointMaxKind)
    throw std::invalid_argument("checkpoint kind must be 1 to 64 bytes");
  std::string out;
  out.reserve(kFixed + kind.size() + payload.size());
  out.append(kMagic, sizeof kMagic);
  put_le<std::uint32_t>(out, version);
  put_le<std::uint32_t>(out, static_cast<std::uint32_t>(kind.size()));
  out.append(kind);
  put_le<std::uint64_t>(out, payload.size());
  out.append(payload);
  put_le<std::uint32_t>(out, crc_of(payload));
  return out;
}

namespace {
constexpr std::size_t kMaxHead = 16 + kCheckpointMaxKind + 8;  // the longest header

struct Header {
  std::size_t head = 0;      // where the payload starts
  std::size_t payload = 0;   // its length
};

// Every check of the container but the CRC, on the first min(size, kMaxHead) bytes of a
// checkpoint of `size` bytes (the header's fields all lie there).
Header parse_header(std::string_view b, std::size_t size, std::string_view kind, const std::string& name) {
  if (size == 0) refuse(name, "empty file (truncated checkpoint)");
  const std::size_t m = std::min(size, sizeof kMagic);
  if (std::memcmp(b.data(), kMagic, m) != 0)
    refuse(name, "not a scarp checkpoint (no SCARPCKP signature)");
  if (size < 12) truncated(name, size, "header");
  const auto version = get_le<std::uint32_t>(b, 8);
  if (version != kCheckpointVersion)
    refuse(name, "checkpoint format version " + std::to_string(version) + ", this scarp reads " +
                     std::to_string(kCheckpointVersion) +
                     " (written by another scarp version; the stage restarts without it)");
  if (size < 16) truncated(name, size, "header");
  const auto klen = get_le<std::uint32_t>(b, 12);
  if (klen == 0 || klen > kCheckpointMaxKind)
    refuse(name, "corrupt checkpoint header (kind length " + std::to_string(klen) + ")");
  if (size < 16 + std::size_t{klen} + 8) truncated(name, size, "header");
  const std::string_view k = b.substr(16, klen);
  if (k != kind)
    refuse(name, "holds a '" + printable(k) + "' checkpoint, expected '" + printable(kind) + "'");
  const auto plen = get_le<std::uint64_t>(b, 16 + klen);
  const std::size_t head = 16 + std::size_t{klen} + 8;
  const std::size_t room = size - head;  // payload + CRC present
  if (room < 4 || plen > room - 4)
    refuse(name, "truncated checkpoint (" + std::to_string(size) + " bytes; the header announces " +
                     std::to_string(plen) + " payload bytes, " +
                     std::to_string(room < 4 ? 0 : room - 4) + " are present)");
  if (plen < room - 4)
    refuse(name, "corrupt checkpoint (" + std::to_string(room - 4 - plen) +
                     " unexpected bytes after the payload)");
  return {head, static_cast<std::size_t>(plen)};
}

void check_crc(std::uint32_t stored, std::uint32_t actual, const std::string& name) {
  if (stored != actual)
    refuse(name, "corrupt checkpoint (CRC-32 mismatch: stored " + hex32(stored) + ", computed " +
                     hex32(actual) + ")");
}

// The payload inside a checkpoint's bytes, every check passed (a view into `b`).
std::string_view checked_payload(std::string_view b, std::string_view kind, const std::string& name) {
  const Header h = parse_header(b.substr(0, std::min(b.size(), kMaxHead)), b.size(), kind, name);
  const std::string_view payload = b.substr(h.head, h.payload);
  check_crc(get_le<std::uint32_t>(b, h.head + h.payload), crc_of(payload), name);
  return payload;
}

// Whether the file at `path` is a valid checkpoint of `kind` (decode_checkpoint would accept
// its bytes), read through a small buffer: the rotation in save_checkpoint asks this of a
// bed-sized file at every save, and reading it whole into memory cost ~45 ms of an 8 MB
// checkpoint's ~100 (fresh pages), against ~2 ms this way.
bool checkpoint_file_intact(const std::string& path, std::string_view kind) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) return false;
  const auto size = static_cast<std::size_t>(st.st_size);
  std::string buf(std::max<std::size_t>(kMaxHead, 1 << 20), '\0');
  auto read_at = [&](std::size_t off, std::size_t n) {  // n <= buf.size(); false if short
    std::size_t got = 0;
    while (got < n) {
      const ssize_t r = ::pread(fd, buf.data() + got, n - got, static_cast<off_t>(off + got));
      if (r < 0 && errno == EINTR) continue;
      if (r <= 0) return false;
      got += static_cast<std::size_t>(r);
    }
    return true;
  };
  try {
    const std::size_t first = std::min(size, kMaxHead);
    if (!read_at(0, first)) return false;
    const Header h = parse_header(std::string_view(buf.data(), first), size, kind, path);
    std::uint32_t c = crc_of({});
    for (std::size_t off = 0; off < h.payload;) {
      const std::size_t n = std::min(buf.size(), h.payload - off);
      if (!read_at(h.head + off, n)) return false;
      c = crc_of(std::string_view(buf.data(), n), c);
      off += n;
    }
    if (!read_at(h.head + h.payload, 4)) return false;
    check_crc(get_le<std::uint32_t>(std::string_view(buf.data(), 4), 0), c, path);
  } catch (const CheckpointError&) {
    return false;
  }
  return true;
}
}  // namespace

std::string decode_checkpoint(std::string_view b, std::string_view kind, const std::string& name) {
  return std::string(checked_payload(b, kind, name));
}

std::string checkpoint_path(const std::string& dir, const std::string& stem) {
  return (std::filesystem::path(dir) / (stem + ".ckpt")).string();
}

std::string previous_checkpoint_path(const std::string& dir, const std::string& stem) {
  return (std::filesystem::path(dir) / (stem + ".prev.ckpt")).string();
}

void save_checkpoint(const std::string& dir, const std::string& stem, std::string_view kind,
                     std::string_view payload) {
  std::error_code ec;
  if (!dir.empty()) {
    std::filesystem::create_directories(dir, ec);
    if (ec) throw RunError("cannot create the checkpoint folder " + dir + ": " + ec.message());
  }
  const std::string cur = checkpoint_path(dir, stem);
  const std::string prev = previous_checkpoint_path(dir, stem);
  const std::string next = (std::filesystem::path(dir) / (stem + ".next.ckpt")).string();
  // 1. the new one, complete and on disk, beside the others (throws; nothing else changed)
  write_file_atomic(next, encode_checkpoint(kind, payload));
  // 2. the current one becomes the previous one, if it is good (a bad one is not worth
  //    keeping over a good previous one)
  const bool cur_good = checkpoint_file_intact(cur, kind);
  if (cur_good && std::rename(cur.c_str(), prev.c_str()) != 0)
    throw RunError("cannot rotate checkpoint " + cur + " to " + prev + ": " + std::strerror(errno));
  // 3. the new one becomes the current one
  if (std::rename(next.c_str(), cur.c_str()) != 0)
    throw RunError("cannot write checkpoint " + cur + ": " + std::strerror(errno));
  sync_dir(dir);
}

std::optional<std::string> load_checkpoint(const std::string& dir, const std::string& stem,
                                           std::string_view kind, const WarningSink& warn_in) {
  const WarningSink& warn = warn_in ? warn_in : WarningSink(default_warn);
  const std::string cur = checkpoint_path(dir, stem);
  const std::string prev = previous_checkpoint_path(dir, stem);
  bool refused = false;
  for (const std::string& p : {cur, prev}) {
    if (!exists(p)) {
      if (p == cur && exists(prev)) {
        warn(cur + ": missing (a save was interrupted)");
        refused = true;
      }
      continue;
    }
    try {
      std::string payload = decode_checkpoint(read_file(p), kind, p);
      if (refused) warn("resuming from the previous checkpoint " + p);
      return payload;
    } catch (const std::exception& e) {  // CheckpointError, or unreadable (InputError)
      warn(std::string(e.what()) + "; checkpoint ignored");
      refused = true;
    }
  }
  return std::nullopt;
}

}  // namespace scarp
