// The MCAP writer (see mcap_writer.hpp), record by record as the specification lays them out
// (https://mcap.dev/spec, "Records" and "Serialization"): every record is <opcode u8><content length
// u64><content>; integers are little-endian; a String is a uint32 byte length and UTF-8 bytes; a Map or
// Array is a uint32 byte length and its entries.
#include "io/mcap/mcap_writer.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <system_error>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <lz4frame.h>
#include <zstd.h>

#include "io/mcap/crc32.hpp"

namespace ef::io::mcap {

namespace {

// The spec's opcodes (those this writer emits).
enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

constexpr char kMagic[8] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};
constexpr std::string_view kLibrary = "eventfleet 0.1.0 (src/io/mcap)";

// Little-endian serialisation into a byte string.
struct Bytes {
  std::string s;

  void u8(std::uint8_t v) { s.push_back(static_cast<char>(v)); }
  void u16(std::uint16_t v) { uint(v, 2); }
  void u32(std::uint32_t v) { uint(v, 4); }
  void u64(std::uint64_t v) { uint(v, 8); }
  void uint(std::uint64_t v, int n) {
    for (int k = 0; k < n; ++k) s.push_back(static_cast<char>((v >> (8 * k)) & 0xFFu));
  }
  void raw(std::string_view b) { s.append(b.data(), b.size()); }
  void str(std::string_view b) {  // String, and uint32 length-prefixed Bytes
    u32(length32(b.size()));
    raw(b);
  }
  // A uint32 byte length now, filled in by end_prefix(mark) once the entries are written.
  std::size_t begin_prefix() {
    u32(0);
    return s.size();
  }
  void end_prefix(std::size_t mark) {
    const std::uint32_t n = length32(s.size() - mark);
    for (int k = 0; k < 4; ++k) s[mark - 4 + static_cast<std::size_t>(k)] = static_cast<char>((n >> (8 * k)) & 0xFFu);
  }
  static std::uint32_t length32(std::size_t n) {
    if (n > std::numeric_limits<std::uint32_t>::max())
      throw std::invalid_argument("mcap: a string, map or array longer than 4 GiB");
    return static_cast<std::uint32_t>(n);
  }
};

// <opcode><content length><content>
void append_record(std::string& out, std::uint8_t op, std::string_view content) {
  Bytes b;
  b.u8(op);
  b.u64(content.size());
  out += b.s;
  out.append(content.data(), content.size());
}

std::string record(std::uint8_t op, std::string_view content) {
  std::string out;
  append_record(out, op, content);
  return out;
}

}  // namespace

std::string_view compression_field(Compression c) {
  switch (c) {
    case Compression::zstd: return "zstd";
    case Compression::lz4: return "lz4";
    case Compression::none: return "";
  }
  return "";
}

std::string_view compression_name(Compression c) { return c == Compression::none ? "none" : compression_field(c); }

struct McapWriter::Impl {
  std::filesystem::path path, part;
  Compression compression = Compression::zstd;
  std::size_t chunk_size = kDefaultChunkSize;
  std::FILE* file = nullptr;
  bool closed = false;
  std::uint64_t offset = 0;  // bytes written to the file
  Crc32 data_crc;            // from the leading magic up to (not including) Data End
  ZSTD_CCtx* zstd = nullptr;

  // Each Schema and Channel record, serialised once: the summary repeats them byte for byte.
  std::vector<std::string> schemas;   // index id - 1
  std::vector<std::string> channels;  // index id - 1
  std::vector<std::uint32_t> sequence;  // per channel: messages so far

  // The open chunk: its uncompressed records, its messages' times and (per channel, in order) the
  // Message Index entries (log_time, offset into the uncompressed records).
  std::string chunk;
  bool chunk_has_messages = false;
  std::uint64_t chunk_start = 0, chunk_end = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index;

  std::vector<std::string> chunk_indexes;  // Chunk Index record contents, for the summary
  std::uint64_t messages = 0, message_start = 0, message_end = 0;
  std::map<std::uint16_t, std::uint64_t> channel_counts;

  ~Impl() {
    if (zstd) ZSTD_freeCCtx(zstd);
    if (file) {
      std::fclose(file);
      std::error_code ec;
      std::filesystem::remove(part, ec);
    }
  }

  // Removes the part file and throws: nothing half-written stays behind.
  [[noreturn]] void fail(const std::string& what) {
    if (file) {
      std::fclose(file);
      file = nullptr;
    }
    std::error_code ec;
    std::filesystem::remove(part, ec);
    closed = true;
    throw McapError(what);
  }

  void check_open(const char* call) const {
    if (closed) throw std::logic_error(fmt::format("McapWriter::{}: the writer is closed", call));
  }

  void put(std::string_view bytes, bool data_section) {
    if (bytes.empty()) return;
    if (std::fwrite(bytes.data(), 1, bytes.size(), file) != bytes.size())
      fail(fmt::format("cannot write '{}': {}", part.string(), std::strerror(errno)));
    offset += bytes.size();
    if (data_section) data_crc.update(bytes);
  }

  std::string compress(const std::string& in) {
    switch (compression) {
      case Compression::none: return in;
      case Compression::zstd: {
        if (!zstd && !(zstd = ZSTD_createCCtx())) throw std::bad_alloc();
        std::string out(ZSTD_compressBound(in.size()), '\0');
        const std::size_t n = ZSTD_compressCCtx(zstd, out.data(), out.size(), in.data(), in.size(), ZSTD_CLEVEL_DEFAULT);
        if (ZSTD_isError(n)) throw std::runtime_error(fmt::format("zstd: {}", ZSTD_getErrorName(n)));
        out.resize(n);
        return out;
      }
      case Compression::lz4: {
        LZ4F_preferences_t prefs;
        std::memset(&prefs, 0, sizeof prefs);
        prefs.frameInfo.contentSize = in.size();  // lets a reader size its buffer from the frame
        std::string out(LZ4F_compressFrameBound(in.size(), &prefs), '\0');
        const std::size_t n = LZ4F_compressFrame(out.data(), out.size(), in.data(), in.size(), &prefs);
        if (LZ4F_isError(n)) throw std::runtime_error(fmt::format("lz4: {}", LZ4F_getErrorName(n)));
        out.resize(n);
        return out;
      }
    }
    return in;
  }

  // The open chunk as a Chunk record and its Message Index records; its Chunk Index for the summary.
  void flush_chunk() {
    if (chunk.empty()) return;
    const std::string compressed = compress(chunk);
    const std::string_view field = compression_field(compression);
    Bytes c;
    c.u64(chunk_has_messages ? chunk_start : 0);
    c.u64(chunk_has_messages ? chunk_end : 0);
    c.u64(chunk.size());
    c.u32(crc32(chunk));
    c.str(field);
    c.u64(compressed.size());
    c.raw(compressed);
    const std::uint64_t chunk_offset = offset;
    put(record(kChunk, c.s), true);
    const std::uint64_t chunk_length = offset - chunk_offset;

    // One Message Index per channel with messages in the chunk, right after it.
    std::vector<std::pair<std::uint16_t, std::uint64_t>> index_offsets;
    const std::uint64_t index_start = offset;
    for (const auto& [channel, entries] : chunk_index) {
      Bytes m;
      m.u16(channel);
      m.u32(Bytes::length32(entries.size() * 16));
      for (const auto& [time, at] : entries) {
        m.u64(time);
        m.u64(at);
      }
      index_offsets.emplace_back(channel, offset);
      put(record(kMessageIndex, m.s), true);
    }

    Bytes ci;
    ci.u64(chunk_has_messages ? chunk_start : 0);
    ci.u64(chunk_has_messages ? chunk_end : 0);
    ci.u64(chunk_offset);
    ci.u64(chunk_length);
    const std::size_t mark = ci.begin_prefix();
    for (const auto& [channel, at] : index_offsets) {
      ci.u16(channel);
      ci.u64(at);
    }
    ci.end_prefix(mark);
    ci.u64(offset - index_start);
    ci.str(field);
    ci.u64(compressed.size());
    ci.u64(chunk.size());
    chunk_indexes.push_back(std::move(ci.s));

    chunk.clear();
    chunk_index.clear();
    chunk_has_messages = false;
  }
};

McapWriter::McapWriter(const std::filesystem::path& path, Compression compression, std::size_t chunk_size)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.path = path;
  m.part = path;
  m.part += ".part";
  m.compression = compression;
  m.chunk_size = std::max<std::size_t>(chunk_size, 1);
  m.file = std::fopen(m.part.c_str(), "wb");
  if (!m.file) {
    const int err = errno;
    m.closed = true;
    throw McapError(fmt::format("cannot write '{}': {}", path.string(), std::strerror(err)));
  }
  std::setvbuf(m.file, nullptr, _IOFBF, 1 << 20);
  Bytes h;
  h.str("");  // profile: none of the well-known ones (messages are plain JSON)
  h.str(kLibrary);
  m.put(std::string_view(kMagic, sizeof kMagic), true);
  m.put(record(kHeader, h.s), true);
}

McapWriter::~McapWriter() = default;

std::uint16_t McapWriter::add_schema(std::string_view name, std::string_view encoding, std::string_view data) {
  Impl& m = *impl_;
  m.check_open("add_schema");
  if (m.schemas.size() >= std::numeric_limits<std::uint16_t>::max())
    throw std::invalid_argument("McapWriter::add_schema: more than 65535 schemas");
  const auto id = static_cast<std::uint16_t>(m.schemas.size() + 1);
  Bytes s;
  s.u16(id);
  s.str(name);
  s.str(encoding);
  s.str(data);
  m.schemas.push_back(record(kSchema, s.s));
  m.chunk += m.schemas.back();  // in the data section before any channel that names it
  return id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding,
                                      const std::map<std::string, std::string>& metadata) {
  Impl& m = *impl_;
  m.check_open("add_channel");
  if (schema_id > m.schemas.size())
    throw std::invalid_argument(fmt::format("McapWriter::add_channel: no schema with id {}", schema_id));
  if (m.channels.size() >= std::numeric_limits<std::uint16_t>::max())
    throw std::invalid_argument("McapWriter::add_channel: more than 65535 channels");
  const auto id = static_cast<std::uint16_t>(m.channels.size() + 1);
  Bytes c;
  c.u16(id);
  c.u16(schema_id);
  c.str(topic);
  c.str(message_encoding);
  const std::size_t mark = c.begin_prefix();
  for (const auto& [key, value] : metadata) {
    c.str(key);
    c.str(value);
  }
  c.end_prefix(mark);
  m.channels.push_back(record(kChannel, c.s));
  m.sequence.push_back(0);
  m.chunk += m.channels.back();  // before any message on it
  return id;
}

void McapWriter::write(std::uint16_t channel_id, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
                       std::string_view data) {
  Impl& m = *impl_;
  m.check_open("write");
  if (channel_id == 0 || channel_id > m.channels.size())
    throw std::invalid_argument(fmt::format("McapWriter::write: no channel with id {}", channel_id));
  Bytes r;
  r.u8(kMessage);
  r.u64(2 + 4 + 8 + 8 + data.size());
  r.u16(channel_id);
  r.u32(m.sequence[channel_id - 1u]++);
  r.u64(log_time_ns);
  r.u64(publish_time_ns);
  m.chunk_index[channel_id].emplace_back(log_time_ns, m.chunk.size());
  m.chunk += r.s;
  m.chunk.append(data.data(), data.size());

  if (!m.chunk_has_messages) {
    m.chunk_start = m.chunk_end = log_time_ns;
    m.chunk_has_messages = true;
  } else {
    m.chunk_start = std::min(m.chunk_start, log_time_ns);
    m.chunk_end = std::max(m.chunk_end, log_time_ns);
  }
  if (m.messages == 0) {
    m.message_start = m.message_end = log_time_ns;
  } else {
    m.message_start = std::min(m.message_start, log_time_ns);
    m.message_end = std::max(m.message_end, log_time_ns);
  }
  ++m.messages;
  ++m.channel_counts[channel_id];
  if (m.chunk.size() >= m.chunk_size) m.flush_chunk();
}

void McapWriter::close() {
  Impl& m = *impl_;
  m.check_open("close");
  m.flush_chunk();
  {
    Bytes e;
    e.u32(m.data_crc.value());
    m.put(record(kDataEnd, e.s), false);
  }

  // The summary, grouped by opcode; each group's place for its Summary Offset.
  const std::uint64_t summary_start = m.offset;
  std::string summary;
  struct Group {
    std::uint8_t op;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](std::uint8_t op, auto&& write_records) {
    const std::size_t begin = summary.size();
    write_records();
    if (summary.size() > begin) groups.push_back({op, summary_start + begin, summary.size() - begin});
  };
  group(kSchema, [&] {
    for (const auto& s : m.schemas) summary += s;
  });
  group(kChannel, [&] {
    for (const auto& c : m.channels) summary += c;
  });
  group(kStatistics, [&] {
    Bytes s;
    s.u64(m.messages);
    s.u16(static_cast<std::uint16_t>(m.schemas.size()));
    s.u32(static_cast<std::uint32_t>(m.channels.size()));
    s.u32(0);  // attachments
    s.u32(0);  // metadata
    s.u32(static_cast<std::uint32_t>(m.chunk_indexes.size()));
    s.u64(m.message_start);
    s.u64(m.message_end);
    const std::size_t mark = s.begin_prefix();
    for (const auto& [channel, count] : m.channel_counts) {
      s.u16(channel);
      s.u64(count);
    }
    s.end_prefix(mark);
    append_record(summary, kStatistics, s.s);
  });
  group(kChunkIndex, [&] {
    for (const auto& c : m.chunk_indexes) append_record(summary, kChunkIndex, c);
  });
  const std::uint64_t summary_offset_start = summary_start + summary.size();
  for (const auto& g : groups) {
    Bytes o;
    o.u8(g.op);
    o.u64(g.start);
    o.u64(g.length);
    append_record(summary, kSummaryOffset, o.s);
  }
  // The Footer; its CRC covers the summary, the summary offsets and the Footer up to summary_crc.
  Bytes f;
  f.u8(kFooter);
  f.u64(8 + 8 + 4);
  f.u64(summary_start);
  f.u64(summary_offset_start);
  Crc32 crc;
  crc.update(summary);
  crc.update(f.s);
  f.u32(crc.value());
  summary += f.s;
  summary.append(kMagic, sizeof kMagic);
  m.put(summary, false);

  if (std::fflush(m.file) != 0) m.fail(fmt::format("cannot write '{}': {}", m.part.string(), std::strerror(errno)));
  const int closed_rc = std::fclose(m.file);
  m.file = nullptr;
  if (closed_rc != 0) m.fail(fmt::format("cannot write '{}': {}", m.part.string(), std::strerror(errno)));
  std::error_code ec;
  std::filesystem::rename(m.part, m.path, ec);
  if (ec) m.fail(fmt::format("cannot move '{}' to '{}': {}", m.part.string(), m.path.string(), ec.message()));
  m.closed = true;
}

bool McapWriter::closed() const { return impl_->closed; }
std::uint64_t McapWriter::message_count() const { return impl_->messages; }
std::uint64_t McapWriter::bytes_written() const { return impl_->offset; }
const std::filesystem::path& McapWriter::path() const { return impl_->path; }

}  // namespace ef::io::mcap
