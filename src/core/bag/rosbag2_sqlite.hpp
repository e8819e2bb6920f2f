// ROS 2 bags in SQLite3 storage (rosbag2_storage_default_plugins' sqlite3
// layout): a "topics" table (id, name, type, serialization_format), a
// "messages" table (topic_id, timestamp in ns, data: the CDR bytes) and, from
// ROS 2 Iron on, "message_definitions" (topic_type, encoding,
// encoded_message_definition). Read through Debian's libsqlite3, read-only.
// A bag recorded with per-message zstd compression (metadata.yaml
// compression_mode: MESSAGE) is decompressed message by message.
#pragma once

#include "bag/container.hpp"

namespace gyrf::core::bag {

// One .db3 file (a regular file: the caller checks). compressed_messages:
// each message's data is a zstd frame; file_bytes: the file's size, for the
// inflation budget (compression.hpp). Throws Error(io) when the file cannot
// be opened, Error(bad_data) naming the file when it is not a rosbag2
// database (its topics or messages missing or not tables).
std::unique_ptr<Container> open_rosbag2_sqlite(const std::string &db3_path, bool compressed_messages,
                                               std::uint64_t file_bytes);

} // namespace gyrf::core::bag
