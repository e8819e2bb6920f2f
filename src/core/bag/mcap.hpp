// MCAP files (the ROS 2 default storage since Iron), read from their bytes in
// memory. Written by hand because Debian packages no MCAP library for C++;
// the layout followed is the MCAP format specification (mcap.dev/spec,
// version 0): the magic "\x89MCAP0\r\n" at both ends; records of an opcode
// byte, a uint64 length and the content; chunks holding compressed records
// ("", "zstd" or "lz4" frames) with the CRC-32 of their uncompressed bytes;
// a summary section (schemas, channels, chunk indexes, statistics) located
// by the footer, with its own CRC.
//
// Reading: the data section is walked record by record. The summary, when
// present and intact, gives the topics and their counts without a scan and
// lets a topic's reader skip the chunks its chunk index says hold none of its
// messages; without one (an interrupted recording) the walk finds the
// channels as it goes and counting topics takes one pass. A chunk skipped by
// the chunk index is read after all when the message index records after it
// list the topic (a cursor note says so); statistics counts beyond what the
// file could hold are ignored and the messages counted. Each pass inflates
// within a budget (compression.hpp). Every chunk read is
// checked against its CRC (a stored CRC of 0 means "not computed", as the spec
// says). Pure code: no system calls.
#pragma once

#include "bag/bytes.hpp"
#include "bag/container.hpp"

#include <map>
#include <set>

namespace gyrf::core::bag {

// Whether the bytes start with the MCAP magic.
bool is_mcap(const std::uint8_t *data, std::size_t size);

class McapContainer : public Container {
public:
    // file must outlive the container. Throws Error(bad_data) naming `path`
    // and the offset: no magic, a record running past the end, a summary
    // whose CRC fails.
    McapContainer(ByteSpan file, std::string path);

    const char *format_name() const override { return "MCAP"; }
    const std::string &path() const override { return path_; }
    const std::vector<TopicInfo> &topics() override;
    std::unique_ptr<MessageCursor> messages(const std::string &topic) override;

    struct Schema {
        std::string name, encoding, data;
    };
    struct Channel {
        std::uint16_t schema_id = 0;
        std::string topic, encoding;
    };
    // Chunk offset -> the channels its index lists (from the summary).
    using ChunkChannels = std::map<std::uint64_t, std::set<std::uint16_t>>;

    // For the cursor: schema and channel records met while walking.
    void add_schema(std::uint16_t id, Schema s) { schemas_.emplace(id, std::move(s)); }
    void add_channel(std::uint16_t id, Channel c) { channels_.emplace(id, std::move(c)); }
    const std::map<std::uint16_t, Channel> &channels() const { return channels_; }
    const ChunkChannels *chunk_channels() const { return have_chunk_index_ ? &chunk_channels_ : nullptr; }
    ByteSpan file() const { return file_; }
    std::uint64_t data_end() const { return data_end_; }

private:
    void read_summary();
    void count_by_scan();
    TopicInfo topic_of(std::uint16_t channel_id) const;

    ByteSpan file_;
    std::string path_;
    std::uint64_t data_end_ = 0; // where the walk stops: the summary's start, else the footer's
    std::map<std::uint16_t, Schema> schemas_;
    std::map<std::uint16_t, Channel> channels_;
    ChunkChannels chunk_channels_;
    bool have_chunk_index_ = false;
    std::map<std::uint16_t, std::uint64_t> counts_;
    std::map<std::uint16_t, std::pair<std::int64_t, std::int64_t>> first_last_; // log times, from a scan
    bool have_counts_ = false;
    std::vector<TopicInfo> topics_;
    bool topics_ready_ = false;
};

} // namespace gyrf::core::bag
