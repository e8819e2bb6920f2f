// ROS 1 bags (format 2.0), read from their bytes in memory. Written by hand:
// Debian's ROS 1 packages are a ROS installation (and C++ rosbag_storage pulls
// in roscpp), which this library must not need. The layout followed is the
// ROS wiki's "Bags/Format/2.0": the line "#ROSBAG V2.0\n"; records of a header
// (uint32 length, then fields of uint32 length and "name=value") and data
// (uint32 length); a bag header record (op 0x03) giving the index position;
// chunks (op 0x05: "none", "bz2" or "lz4", the uncompressed size) holding
// connection (0x07) and message data (0x02) records; after the chunks, the
// connections and one chunk info (0x06) per chunk with its message count per
// connection.
//
// Reading: with an index, the topics and counts come from it and a topic's
// reader decompresses only the chunks that hold it; a bag without one (an
// unindexed, interrupted recording) is walked chunk by chunk. A chunk the
// chunk info says lacks the topic is read after all when the index data
// records after it list the topic's messages (a cursor note says so). Each
// pass inflates within a budget (compression.hpp). Pure code: no system calls.
#pragma once

#include "bag/bytes.hpp"
#include "bag/container.hpp"

#include <map>

namespace gyrf::core::bag {

bool is_rosbag1(const std::uint8_t *data, std::size_t size);

class Rosbag1Container : public Container {
public:
    // file must outlive the container. Throws Error(bad_data) naming path and
    // offset: not a 2.0 bag, a record running past the end, an index that does
    // not parse.
    Rosbag1Container(ByteSpan file, std::string path);

    const char *format_name() const override { return "ROS 1 bag"; }
    const std::string &path() const override { return path_; }
    const std::vector<TopicInfo> &topics() override;
    std::unique_ptr<MessageCursor> messages(const std::string &topic) override;

    struct Connection {
        std::string topic, type, definition;
    };
    ByteSpan file() const { return file_; }
    std::uint64_t data_end() const { return data_end_; }
    std::uint64_t first_record() const { return first_record_; }
    const std::map<std::uint32_t, Connection> &connections() const { return connections_; }
    void add_connection(std::uint32_t id, Connection c) { connections_.emplace(id, std::move(c)); }
    // Chunk offset -> connection -> messages in it (from the index); null without one.
    using ChunkCounts = std::map<std::uint64_t, std::map<std::uint32_t, std::uint32_t>>;
    const ChunkCounts *chunk_counts() const { return indexed_ ? &chunk_counts_ : nullptr; }

private:
    void read_index(std::uint64_t index_pos);

    ByteSpan file_;
    std::string path_;
    std::uint64_t first_record_ = 0, data_end_ = 0;
    bool indexed_ = false;
    std::map<std::uint32_t, Connection> connections_;
    ChunkCounts chunk_counts_;
    std::vector<TopicInfo> topics_;
    bool topics_ready_ = false;
};

} // namespace gyrf::core::bag
