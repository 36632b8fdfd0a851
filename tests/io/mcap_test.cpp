// The MCAP writer (src/io/mcap) against the specification (https://mcap.dev/spec), read back by a small
// reader of its own written here from the spec: every record parsed from the bytes, chunks decompressed
// with libzstd and liblz4's frame API, each CRC recomputed bit by bit (not with the writer's tables),
// every index and summary offset followed to the record it names.
#include <gtest/gtest.h>
#include <lz4frame.h>
#include <zstd.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "io/mcap/crc32.hpp"
#include "io/mcap/mcap_writer.hpp"

namespace {

namespace mcap = ef::io::mcap;

// A fresh folder for one test, removed with everything in it when the test ends.
struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& name)
      : path(std::filesystem::temp_directory_path() /
             ("ef_mcap_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" + name)) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::filesystem::path operator/(const std::string& leaf) const { return path / leaf; }
};

std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// CRC-32 (IEEE, reflected), one bit at a time: independent of the writer's table-driven one.
std::uint32_t bit_crc(std::string_view bytes) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (unsigned char b : bytes) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return ~c;
}

constexpr std::string_view kMagic("\x89MCAP0\r\n", 8);

// Little-endian fields from a byte range; any read past its end throws (a malformed file).
struct Cursor {
  std::string_view b;
  std::size_t pos = 0;

  std::uint64_t uint(int n) {
    need(static_cast<std::size_t>(n));
    std::uint64_t v = 0;
    for (int k = 0; k < n; ++k) v |= std::uint64_t{static_cast<unsigned char>(b[pos + static_cast<std::size_t>(k)])} << (8 * k);
    pos += static_cast<std::size_t>(n);
    return v;
  }
  std::uint8_t u8() { return static_cast<std::uint8_t>(uint(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(uint(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(uint(4)); }
  std::uint64_t u64() { return uint(8); }
  std::string_view take(std::size_t n) {
    need(n);
    auto s = b.substr(pos, n);
    pos += n;
    return s;
  }
  std::string str() { return std::string(take(u32())); }
  std::string_view prefixed32() { return take(u32()); }
  bool done() const { return pos == b.size(); }
  void need(std::size_t n) const {
    if (b.size() - pos < n) throw std::runtime_error("read past the end of a record");
  }
};

struct Record {
  std::uint8_t op = 0;
  std::uint64_t offset = 0;   // of the opcode, in the file (or in the chunk's records)
  std::uint64_t length = 0;   // of the whole record: 1 + 8 + content
  std::string_view content;
};

Record next_record(Cursor& c) {
  Record r;
  r.offset = c.pos;
  r.op = c.u8();
  const std::uint64_t n = c.u64();
  r.content = c.take(n);
  r.length = 9 + n;
  return r;
}

std::string decompress(const std::string& compression, std::string_view in, std::uint64_t size) {
  std::string out(size, '\0');
  if (compression.empty()) {
    EXPECT_EQ(in.size(), size);
    return std::string(in);
  }
  if (compression == "zstd") {
    EXPECT_EQ(ZSTD_findFrameCompressedSize(in.data(), in.size()), in.size()) << "not exactly one zstd frame";
    EXPECT_EQ(ZSTD_getFrameContentSize(in.data(), in.size()), size);
    const std::size_t n = ZSTD_decompress(out.data(), out.size(), in.data(), in.size());
    if (ZSTD_isError(n)) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(n));
    EXPECT_EQ(n, size);
    return out;
  }
  if (compression == "lz4") {
    LZ4F_dctx* ctx = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) throw std::runtime_error("lz4 context");
    std::size_t in_pos = 0, out_pos = 0;
    for (;;) {
      std::size_t dst = out.size() - out_pos, src = in.size() - in_pos;
      const std::size_t r = LZ4F_decompress(ctx, out.data() + out_pos, &dst, in.data() + in_pos, &src, nullptr);
      if (LZ4F_isError(r)) {
        LZ4F_freeDecompressionContext(ctx);
        throw std::runtime_error(std::string("lz4: ") + LZ4F_getErrorName(r));
      }
      in_pos += src;
      out_pos += dst;
      if (r == 0) break;  // the frame is complete
      if (src == 0 && dst == 0) {
        LZ4F_freeDecompressionContext(ctx);
        throw std::runtime_error("lz4: truncated frame");
      }
    }
    LZ4F_freeDecompressionContext(ctx);
    EXPECT_EQ(in_pos, in.size()) << "bytes after the lz4 frame";
    EXPECT_EQ(out_pos, size);
    return out;
  }
  throw std::runtime_error("unknown compression '" + compression + "'");
}

struct Message {
  std::uint16_t channel = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0, publish_time = 0;
  std::string data;
};

struct Channel {
  std::uint16_t schema = 0;
  std::string topic, encoding;
  std::map<std::string, std::string> metadata;
};

// What the reader found, for the tests to compare with what was written.
struct Parsed {
  std::string library;
  std::vector<Message> messages;
  std::map<std::uint16_t, Channel> channels;
  std::map<std::uint16_t, std::string> schema_names;
  std::vector<std::string> compressions;  // one per chunk
  std::size_t chunks = 0;
};

// Reads the whole file and checks every structural rule of the spec on the way (gtest EXPECTs).
Parsed parse(const std::string& file) {
  Parsed out;
  EXPECT_GE(file.size(), 2 * kMagic.size());
  EXPECT_EQ(std::string_view(file).substr(0, 8), kMagic) << "leading magic";
  EXPECT_EQ(std::string_view(file).substr(file.size() - 8), kMagic) << "trailing magic";
  Cursor c{std::string_view(file).substr(0, file.size() - 8), 8};

  const Record header = next_record(c);
  EXPECT_EQ(header.op, 0x01) << "the first record is the Header";
  {
    Cursor h{header.content};
    EXPECT_EQ(h.str(), "");
    out.library = h.str();
    EXPECT_TRUE(h.done());
  }

  // The data section: Schema, Channel and Chunk records, each chunk followed by its Message Indexes.
  std::map<std::uint16_t, std::string> schema_records, channel_records;  // whole records, for the summary
  struct ChunkSeen {
    std::uint64_t offset, length, start, end, compressed, uncompressed;
    std::string compression;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
    std::uint64_t index_length = 0;
  };
  std::vector<ChunkSeen> chunks;
  std::uint64_t data_end = 0;
  std::uint32_t data_crc = 0;
  std::map<std::uint16_t, std::uint64_t> channel_counts;
  Record r = next_record(c);
  while (r.op != 0x0F) {
    if (r.op == 0x06) {
      Cursor k{r.content};
      ChunkSeen seen{r.offset, r.length, k.u64(), k.u64(), 0, k.u64(), {}, {}, 0};
      const std::uint32_t crc = k.u32();
      seen.compression = k.str();
      const std::uint64_t compressed_size = k.u64();
      const std::string_view compressed = k.take(compressed_size);
      EXPECT_TRUE(k.done());
      seen.compressed = compressed_size;
      const std::string records = decompress(seen.compression, compressed, seen.uncompressed);
      EXPECT_EQ(bit_crc(records), crc) << "chunk at " << r.offset << ": uncompressed_crc";
      EXPECT_NE(crc, 0u) << "the writer computes every chunk's CRC";

      // The chunk's own records; the messages' times and offsets for the Message Indexes.
      std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> expected_index;
      std::uint64_t start = UINT64_MAX, end = 0;
      Cursor in{records};
      while (!in.done()) {
        const Record inner = next_record(in);
        Cursor f{inner.content};
        if (inner.op == 0x03) {
          const std::uint16_t id = f.u16();
          EXPECT_NE(id, 0);
          out.schema_names[id] = f.str();
          f.str();
          f.prefixed32();
          schema_records[id] = std::string(records.substr(inner.offset, inner.length));
        } else if (inner.op == 0x04) {
          const std::uint16_t id = f.u16();
          Channel ch;
          ch.schema = f.u16();
          EXPECT_TRUE(ch.schema == 0 || out.schema_names.count(ch.schema)) << "channel before its schema";
          ch.topic = f.str();
          ch.encoding = f.str();
          Cursor m{f.prefixed32()};
          while (!m.done()) {
            std::string key = m.str();
            ch.metadata[key] = m.str();
          }
          out.channels[id] = ch;
          channel_records[id] = std::string(records.substr(inner.offset, inner.length));
        } else if (inner.op == 0x05) {
          Message msg;
          msg.channel = f.u16();
          msg.sequence = f.u32();
          msg.log_time = f.u64();
          msg.publish_time = f.u64();
          msg.data = std::string(f.take(inner.content.size() - 22));
          EXPECT_TRUE(out.channels.count(msg.channel)) << "message before its channel";
          expected_index[msg.channel].emplace_back(msg.log_time, inner.offset);
          start = std::min(start, msg.log_time);
          end = std::max(end, msg.log_time);
          ++channel_counts[msg.channel];
          out.messages.push_back(std::move(msg));
          continue;
        } else {
          ADD_FAILURE() << "opcode " << int(inner.op) << " inside a chunk";
        }
        EXPECT_TRUE(f.done()) << "unread bytes in record " << int(inner.op);
      }
      if (expected_index.empty()) start = end = 0;
      EXPECT_EQ(seen.start, start) << "chunk message_start_time";
      EXPECT_EQ(seen.end, end) << "chunk message_end_time";

      // Exactly one Message Index per channel with messages in the chunk, right after it.
      const std::uint64_t index_start = c.pos;
      std::set<std::uint16_t> indexed;
      for (std::size_t n = 0; n < expected_index.size(); ++n) {
        const Record mi = next_record(c);
        EXPECT_EQ(mi.op, 0x07) << "a Message Index after the chunk";
        Cursor f{mi.content};
        const std::uint16_t channel = f.u16();
        EXPECT_TRUE(indexed.insert(channel).second) << "two indexes for channel " << channel;
        seen.index_offsets[channel] = mi.offset;
        Cursor e{f.prefixed32()};
        std::vector<std::pair<std::uint64_t, std::uint64_t>> entries;
        while (!e.done()) {
          const std::uint64_t t = e.u64();
          entries.emplace_back(t, e.u64());
        }
        EXPECT_TRUE(f.done());
        EXPECT_EQ(entries, expected_index[channel]) << "message index of channel " << channel;
      }
      seen.index_length = c.pos - index_start;
      chunks.push_back(seen);
      out.compressions.push_back(seen.compression);
    } else {
      ADD_FAILURE() << "unexpected opcode " << int(r.op) << " in the data section at " << r.offset;
    }
    r = next_record(c);
  }
  {
    data_end = r.offset;
    Cursor f{r.content};
    data_crc = f.u32();
    EXPECT_TRUE(f.done());
    EXPECT_EQ(data_crc, bit_crc(std::string_view(file).substr(0, data_end))) << "data_section_crc";
  }
  out.chunks = chunks.size();

  // The Footer, 20 bytes of content before the trailing magic; the summary CRC up to its summary_crc.
  const std::size_t footer_at = file.size() - 8 - (1 + 8 + 20);
  Cursor fc{std::string_view(file).substr(footer_at, 29)};
  EXPECT_EQ(fc.u8(), 0x02);
  EXPECT_EQ(fc.u64(), 20u);
  const std::uint64_t summary_start = fc.u64(), summary_offset_start = fc.u64();
  const std::uint32_t summary_crc = fc.u32();
  EXPECT_EQ(summary_start, data_end + 13) << "the summary follows Data End";
  EXPECT_EQ(summary_crc, bit_crc(std::string_view(file).substr(summary_start, footer_at + 25 - summary_start)))
      << "summary_crc";

  // The summary: grouped by opcode, Schema and Channel copies byte for byte, Statistics, Chunk Indexes.
  Cursor s{std::string_view(file).substr(0, summary_offset_start), summary_start};
  std::map<std::uint8_t, std::pair<std::uint64_t, std::uint64_t>> groups;  // op -> (start, length)
  std::uint8_t last_op = 0;
  std::size_t chunk_index = 0;
  bool statistics = false;
  while (!s.done()) {
    const Record rec = next_record(s);
    if (rec.op != last_op) {
      EXPECT_FALSE(groups.count(rec.op)) << "summary records of opcode " << int(rec.op) << " are not grouped";
      groups[rec.op] = {rec.offset, 0};
      last_op = rec.op;
    }
    groups[rec.op].second += rec.length;
    const std::string whole(std::string_view(file).substr(rec.offset, rec.length));
    Cursor f{rec.content};
    if (rec.op == 0x03) {
      EXPECT_EQ(whole, schema_records[f.u16()]);
    } else if (rec.op == 0x04) {
      EXPECT_EQ(whole, channel_records[f.u16()]);
    } else if (rec.op == 0x0B) {
      EXPECT_FALSE(statistics) << "two Statistics records";
      statistics = true;
      EXPECT_EQ(f.u64(), out.messages.size());
      EXPECT_EQ(f.u16(), schema_records.size());
      EXPECT_EQ(f.u32(), channel_records.size());
      EXPECT_EQ(f.u32(), 0u);
      EXPECT_EQ(f.u32(), 0u);
      EXPECT_EQ(f.u32(), chunks.size());
      std::uint64_t start = UINT64_MAX, end = 0;
      for (const auto& m : out.messages) {
        start = std::min(start, m.log_time);
        end = std::max(end, m.log_time);
      }
      if (out.messages.empty()) start = 0;
      EXPECT_EQ(f.u64(), start);
      EXPECT_EQ(f.u64(), end);
      Cursor m{f.prefixed32()};
      std::map<std::uint16_t, std::uint64_t> counts;
      while (!m.done()) {
        const std::uint16_t ch = m.u16();
        counts[ch] = m.u64();
      }
      EXPECT_EQ(counts, channel_counts);
      if (!counts.empty()) {
        EXPECT_TRUE(groups.count(0x04)) << "Channels before a Statistics that counts per channel";
      }
    } else if (rec.op == 0x08) {
      EXPECT_LT(chunk_index, chunks.size()) << "more chunk indexes than chunks";
      if (chunk_index >= chunks.size()) break;
      const ChunkSeen& k = chunks[chunk_index++];
      EXPECT_EQ(f.u64(), k.start);
      EXPECT_EQ(f.u64(), k.end);
      EXPECT_EQ(f.u64(), k.offset) << "chunk_start_offset";
      EXPECT_EQ(f.u64(), k.length) << "chunk_length";
      Cursor m{f.prefixed32()};
      std::map<std::uint16_t, std::uint64_t> offsets;
      while (!m.done()) {
        const std::uint16_t ch = m.u16();
        offsets[ch] = m.u64();
      }
      EXPECT_EQ(offsets, k.index_offsets) << "message_index_offsets";
      EXPECT_EQ(f.u64(), k.index_length) << "message_index_length";
      EXPECT_EQ(f.str(), k.compression);
      EXPECT_EQ(f.u64(), k.compressed);
      EXPECT_EQ(f.u64(), k.uncompressed);
      EXPECT_TRUE(f.done());
      // The offset really is that chunk's record.
      EXPECT_EQ(static_cast<unsigned char>(file[k.offset]), 0x06);
      continue;
    } else {
      ADD_FAILURE() << "opcode " << int(rec.op) << " in the summary";
    }
    if (rec.op != 0x0B) continue;
    EXPECT_TRUE(f.done());
  }
  EXPECT_EQ(chunk_index, chunks.size()) << "a Chunk Index for every chunk";
  EXPECT_TRUE(statistics);

  // The Summary Offsets: one per group, each pointing at exactly that group's bytes.
  Cursor o{std::string_view(file).substr(0, footer_at), summary_offset_start};
  std::map<std::uint8_t, std::pair<std::uint64_t, std::uint64_t>> offsets;
  while (!o.done()) {
    const Record rec = next_record(o);
    EXPECT_EQ(rec.op, 0x0E);
    Cursor f{rec.content};
    const std::uint8_t op = f.u8();
    const std::uint64_t start = f.u64();
    offsets[op] = {start, f.u64()};
    EXPECT_TRUE(f.done());
  }
  EXPECT_EQ(offsets, groups) << "summary offsets";
  return out;
}

std::string random_bytes(std::mt19937& g, std::size_t n) {
  std::string s(n, '\0');
  for (auto& ch : s) ch = static_cast<char>(g());
  return s;
}

struct Written {
  std::vector<Message> messages;
  std::map<std::uint16_t, Channel> channels;
};

// Three channels on two schemas (and one with none), messages of every size, the chunk size small
// enough for many chunks, one payload larger than a chunk, one empty, and log times out of order.
Written write_sample(const std::filesystem::path& path, mcap::Compression compression) {
  std::mt19937 g(42);
  Written w;
  mcap::McapWriter writer(path, compression, 4096);
  const auto pose = writer.add_schema("foxglove.PoseInFrame", "jsonschema", R"({"type":"object"})");
  const auto event = writer.add_schema("eventfleet.Event", "jsonschema", R"({"type":"object","title":"e"})");
  const auto a = writer.add_channel(pose, "/uav1/pose", "json", {{"vehicle", "uav1"}, {"k", ""}});
  const auto b = writer.add_channel(event, "/events", "json");
  const auto raw = writer.add_channel(0, "/raw", "x-bytes");
  w.channels[a] = {pose, "/uav1/pose", "json", {{"vehicle", "uav1"}, {"k", ""}}};
  w.channels[b] = {event, "/events", "json", {}};
  w.channels[raw] = {0, "/raw", "x-bytes", {}};
  std::map<std::uint16_t, std::uint32_t> seq;
  for (int k = 0; k < 600; ++k) {
    const std::uint16_t ch = k % 7 == 0 ? b : (k % 11 == 0 ? raw : a);
    std::uint64_t t = 20'000'000ULL * static_cast<std::uint64_t>(k);
    if (k == 301) t -= 50'000'000ULL;  // earlier than the one before it
    std::string data;
    if (ch == a) {
      data = R"({"timestamp":{"sec":)" + std::to_string(t / 1000000000ULL) + R"(,"nsec":0},"x":)" + std::to_string(k) + "}";
    } else if (ch == raw) {
      data = random_bytes(g, k == 55 ? 20000 : (k == 77 ? 0 : static_cast<std::size_t>(g() % 300)));
    } else {
      data = std::string(static_cast<std::size_t>(k), 'e');
    }
    writer.write(ch, t, t + 1, data);
    w.messages.push_back({ch, seq[ch]++, t, t + 1, data});
  }
  EXPECT_EQ(writer.message_count(), 600u);
  writer.close();
  EXPECT_EQ(writer.bytes_written(), std::filesystem::file_size(path));
  return w;
}

class McapRoundTrip : public ::testing::TestWithParam<mcap::Compression> {};

TEST_P(McapRoundTrip, ReadsBackEveryRecordIndexAndChecksum) {
  const TempDir dir(std::string("round_trip_") + std::string(mcap::compression_name(GetParam())));
  const auto path = dir / "sample.mcap";
  const Written w = write_sample(path, GetParam());
  EXPECT_FALSE(std::filesystem::exists(dir / "sample.mcap.part"));
  const std::string file = read_file(path);
  const Parsed p = parse(file);
  EXPECT_FALSE(p.library.empty());
  EXPECT_GT(p.chunks, 10u) << "a 4 KiB chunk size gives many chunks";
  for (const auto& c : p.compressions) EXPECT_EQ(c, std::string(mcap::compression_field(GetParam())));
  ASSERT_EQ(p.channels.size(), w.channels.size());
  for (const auto& [id, ch] : w.channels) {
    ASSERT_TRUE(p.channels.count(id));
    EXPECT_EQ(p.channels.at(id).topic, ch.topic);
    EXPECT_EQ(p.channels.at(id).encoding, ch.encoding);
    EXPECT_EQ(p.channels.at(id).schema, ch.schema);
    EXPECT_EQ(p.channels.at(id).metadata, ch.metadata);
  }
  EXPECT_EQ(p.schema_names.at(1), "foxglove.PoseInFrame");
  EXPECT_EQ(p.schema_names.at(2), "eventfleet.Event");
  ASSERT_EQ(p.messages.size(), w.messages.size());
  for (std::size_t k = 0; k < w.messages.size(); ++k) {
    EXPECT_EQ(p.messages[k].channel, w.messages[k].channel) << "message " << k;
    EXPECT_EQ(p.messages[k].sequence, w.messages[k].sequence) << "message " << k;
    EXPECT_EQ(p.messages[k].log_time, w.messages[k].log_time) << "message " << k;
    EXPECT_EQ(p.messages[k].publish_time, w.messages[k].publish_time) << "message " << k;
    EXPECT_EQ(p.messages[k].data, w.messages[k].data) << "message " << k;
  }
}

INSTANTIATE_TEST_SUITE_P(Compressions, McapRoundTrip,
                         ::testing::Values(mcap::Compression::none, mcap::Compression::zstd, mcap::Compression::lz4),
                         [](const auto& info) { return std::string(mcap::compression_name(info.param)); });

TEST(Crc32, MatchesTheStandardCheckValueAndTheBitwiseDefinition) {
  EXPECT_EQ(mcap::crc32("123456789"), 0xCBF43926u);
  EXPECT_EQ(mcap::crc32(""), 0u);
  std::mt19937 g(7);
  const std::string data = random_bytes(g, 10007);
  for (std::size_t split : {0u, 1u, 7u, 8u, 9u, 4096u, 10007u}) {
    mcap::Crc32 c;
    c.update(std::string_view(data).substr(0, split));
    c.update(std::string_view(data).substr(split));
    EXPECT_EQ(c.value(), bit_crc(data)) << "split at " << split;
  }
}

TEST(McapWriter, EmptyFileIsValid) {
  const TempDir dir("empty");
  mcap::McapWriter writer(dir / "empty.mcap", mcap::Compression::zstd);
  writer.close();
  const Parsed p = parse(read_file(dir / "empty.mcap"));
  EXPECT_EQ(p.messages.size(), 0u);
  EXPECT_EQ(p.chunks, 0u);
}

TEST(McapWriter, UnwritablePathThrowsAndLeavesNothing) {
  const TempDir dir("unwritable");
  // A folder that is a file: the part file cannot be created (as root too).
  std::ofstream(dir / "file") << "x";
  EXPECT_THROW(mcap::McapWriter(dir / "file" / "out.mcap", mcap::Compression::zstd), mcap::McapError);
  EXPECT_THROW(mcap::McapWriter(dir / "missing" / "out.mcap"), ef::InputError);
  try {
    mcap::McapWriter writer(dir / "missing" / "out.mcap");
  } catch (const mcap::McapError& e) {
    EXPECT_NE(std::string(e.what()).find("missing/out.mcap"), std::string::npos) << e.what();
  }
  // A path that is a folder: everything is written, the rename fails, and the part file goes.
  std::filesystem::create_directory(dir / "folder.mcap");
  {
    mcap::McapWriter writer(dir / "folder.mcap", mcap::Compression::lz4);
    const auto ch = writer.add_channel(0, "/t", "json");
    writer.write(ch, 1, 1, "{}");
    EXPECT_THROW(writer.close(), mcap::McapError);
    EXPECT_THROW(writer.close(), std::logic_error) << "closed after a failure";
  }
  EXPECT_TRUE(std::filesystem::is_directory(dir / "folder.mcap"));
  // A writer dropped before close(): no file at all.
  {
    mcap::McapWriter writer(dir / "dropped.mcap");
    writer.write(writer.add_channel(0, "/t", "json"), 1, 1, "{}");
  }
  std::vector<std::string> left;
  for (const auto& e : std::filesystem::directory_iterator(dir.path)) left.push_back(e.path().filename().string());
  std::sort(left.begin(), left.end());
  EXPECT_EQ(left, (std::vector<std::string>{"file", "folder.mcap"}));
}

TEST(McapWriter, RejectsUnknownIdsAndUseAfterClose) {
  const TempDir dir("misuse");
  mcap::McapWriter writer(dir / "m.mcap", mcap::Compression::none);
  EXPECT_THROW(writer.write(1, 0, 0, "x"), std::invalid_argument);
  EXPECT_THROW(writer.add_channel(3, "/t", "json"), std::invalid_argument);
  const auto ch = writer.add_channel(0, "/t", "json");
  writer.write(ch, 5, 5, "x");
  writer.close();
  EXPECT_TRUE(writer.closed());
  EXPECT_THROW(writer.write(ch, 6, 6, "y"), std::logic_error);
  EXPECT_EQ(parse(read_file(dir / "m.mcap")).messages.size(), 1u);
}

}  // namespace
