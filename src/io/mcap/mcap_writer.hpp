// A writer of MCAP files (MCAP format specification, major version 0: https://mcap.dev/spec), written
// from the specification: the magic, Header, Schema and Channel records, Message records in Chunks
// (zstd frames, LZ4 frames or uncompressed) each followed by its Message Index records, Data End with
// the data section's CRC-32, then the summary (Schemas, Channels, Statistics, Chunk Indexes, grouped by
// opcode), a Summary Offset per group and the Footer with the summary's CRC-32.
//
// The file is written as `path + ".part"` and renamed to `path` by close(): a failure (or a writer
// destroyed without close()) removes the part file, so no half-written MCAP is ever left at `path`.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <string_view>

#include "core/error.hpp"

namespace ef::io::mcap {

// A file that cannot be written (a missing folder, no permission, a full disk): the message names the
// path and the system's reason. It is an InputError since the path is the user's (the command line
// reports it with exit code 2).
class McapError : public InputError {
 public:
  using InputError::InputError;
};

// How chunks are compressed: the spec's well-known "zstd" (a Zstandard frame), "lz4" (an LZ4 *frame*,
// lz4frame.h, not a raw LZ4 block) or "" (none).
enum class Compression { none, zstd, lz4 };
// The Chunk record's `compression` string, and the name on the command line ("none" for "").
std::string_view compression_field(Compression c);
std::string_view compression_name(Compression c);

class McapWriter {
 public:
  static constexpr std::size_t kDefaultChunkSize = 1024 * 1024;  // uncompressed bytes per chunk

  // Opens `path + ".part"` for writing and writes the magic and the Header. Throws McapError.
  // chunk_size: a chunk is closed once its uncompressed records reach this many bytes (at least 1).
  explicit McapWriter(const std::filesystem::path& path, Compression compression = Compression::zstd,
                      std::size_t chunk_size = kDefaultChunkSize);
  ~McapWriter();  // without close(): removes the part file
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // A Schema record (ids from 1). encoding: e.g. "jsonschema"; data: the schema itself.
  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view data);
  // A Channel record (ids from 1) on schema `schema_id` (0: no schema, or one add_schema returned).
  std::uint16_t add_channel(std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding,
                            const std::map<std::string, std::string>& metadata = {});
  // A Message record on `channel_id`; its sequence number is the channel's count of messages so far.
  // Throws std::invalid_argument for an unknown channel, McapError when the file cannot be written.
  void write(std::uint16_t channel_id, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
             std::string_view data);
  // Writes the last chunk, Data End, the summary, the Summary Offsets and the Footer, and renames the
  // part file to `path`. Throws McapError (and leaves nothing behind). Calls after it throw logic_error.
  void close();

  bool closed() const;
  std::uint64_t message_count() const;
  std::uint64_t bytes_written() const;  // the file's size so far
  const std::filesystem::path& path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ef::io::mcap
