#include "bag/mcap.hpp"

#include "bag/compression.hpp"

#include <zlib.h>

#include <cstdint>
#include <cstring>

namespace gyrf::core::bag {

namespace {

constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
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
    kDataEnd = 0x0F,
};
constexpr std::size_t kFooterRecord = 1 + 8 + 20; // opcode, length, content

std::uint32_t crc32_of(const std::uint8_t *data, std::size_t n)
{
    // zlib's crc32 takes a uInt length: feed large spans in pieces.
    uLong crc = crc32(0L, Z_NULL, 0);
    while (n > 0) {
        const std::size_t piece = n > (std::size_t{1} << 30) ? (std::size_t{1} << 30) : n;
        crc = crc32(crc, data, static_cast<uInt>(piece));
        data += piece;
        n -= piece;
    }
    return static_cast<std::uint32_t>(crc);
}

std::string hex32(std::uint32_t v)
{
    char buf[16];
    std::snprintf(buf, sizeof buf, "0x%08x", v);
    return buf;
}

// One record: opcode and content.
struct Record {
    std::uint8_t op;
    ByteSpan content;
    std::uint64_t offset; // of the opcode
};

Record next_record(ByteReader &r, const char *where)
{
    Record rec;
    rec.offset = r.offset();
    rec.op = r.u8(where);
    const std::uint64_t len = r.u64(where);
    if (len > r.left())
        fail_at(r.context(), rec.offset,
                std::string("truncated ") + where + " (opcode " + std::to_string(rec.op) + " claims " +
                    std::to_string(len) + " bytes, " + std::to_string(r.left()) + " left)");
    rec.content = r.bytes(static_cast<std::size_t>(len), where);
    return rec;
}

McapContainer::Schema parse_schema(ByteReader &r, std::uint16_t &id)
{
    id = r.u16("schema record");
    McapContainer::Schema s;
    s.name = std::string(r.string32("schema name"));
    s.encoding = std::string(r.string32("schema encoding"));
    s.data = std::string(r.string32("schema data"));
    return s;
}

McapContainer::Channel parse_channel(ByteReader &r, std::uint16_t &id)
{
    id = r.u16("channel record");
    McapContainer::Channel c;
    c.schema_id = r.u16("channel record");
    c.topic = std::string(r.string32("channel topic"));
    c.encoding = std::string(r.string32("channel message encoding"));
    return c; // the metadata map that follows is not needed
}

// The walk over the data section, top-level records and chunk contents, that
// the topic cursor and the counting scan share.
class Walker {
public:
    // topic "" with every_channel: all messages (the counting scan).
    Walker(McapContainer &bag, std::string topic, bool every_channel)
        : bag_(bag), topic_(std::move(topic)), every_(every_channel), top_(bag.file().sub(0, bag.data_end()), &bag.path()),
          state_(65536, 0), budget_(bag.file().size)
    {
        top_.seek(8);
    }

    // The next wanted message and its channel; false at the end of the data section.
    bool next(RawMessage &out, std::uint16_t &channel)
    {
        for (;;) {
            if (in_chunk_) {
                if (chunk_.at_end()) {
                    in_chunk_ = false;
                    continue;
                }
                const Record rec = next_record(chunk_, "record in a chunk");
                if (take(rec, out, channel))
                    return true;
                continue;
            }
            if (top_.at_end())
                return false; // the file ends without a DataEnd or footer (no summary)
            const Record rec = next_record(top_, "record");
            if (rec.op == kDataEnd) {
                check_data_crc(rec);
                return false;
            }
            if (rec.op == kFooter)
                return false;
            if (rec.op == kChunk) {
                skipped_ = false;
                enter_chunk(rec, false);
                continue;
            }
            if (rec.op == kMessageIndex) {
                // The message index after a chunk the summary's chunk index
                // said lacked the topic: when it lists the topic's messages
                // there, the two disagree and the chunk is read after all.
                ByteReader r(rec.content, &bag_.path());
                const std::uint16_t id = r.u16("message index");
                const std::uint32_t bytes = r.u32("message index");
                if (skipped_ && bytes > 0 && wanted(id, rec.offset)) {
                    notes_.push_back("chunk at offset " + std::to_string(skipped_chunk_.offset) +
                                     ": the summary's chunk index lists none of " + topic_ +
                                     "'s messages, its message index " + std::to_string(bytes / 16) + "; the chunk was read");
                    skipped_ = false;
                    enter_chunk(skipped_chunk_, true);
                }
                continue;
            }
            if (take(rec, out, channel))
                return true;
        }
    }

    // Chunks read against their index (see next()), one line each.
    const std::vector<std::string> &notes() const { return notes_; }

    std::string position() const
    {
        if (in_chunk_)
            return "chunk at offset " + std::to_string(chunk_offset_);
        return "record at offset " + std::to_string(last_offset_);
    }

private:
    bool wanted(std::uint16_t id, std::uint64_t offset)
    {
        std::uint8_t &s = state_[id];
        if (s == 0) {
            const auto it = bag_.channels().find(id);
            if (it == bag_.channels().end())
                fail_at(bag_.path(), offset, "message on channel " + std::to_string(id) + ", which no channel record defines");
            s = every_ || it->second.topic == topic_ ? 1 : 2;
        }
        return s == 1;
    }

    bool take(const Record &rec, RawMessage &out, std::uint16_t &channel)
    {
        ByteReader r(rec.content, &bag_.path());
        last_offset_ = rec.offset;
        if (rec.op == kMessage) {
            const std::uint16_t id = r.u16("message record");
            if (!wanted(id, rec.offset))
                return false;
            r.skip(4, "message record"); // sequence
            const std::uint64_t log_time = r.u64("message record");
            if (log_time > static_cast<std::uint64_t>(INT64_MAX))
                fail_at(bag_.path(), rec.offset, "message log time " + std::to_string(log_time) +
                                                     " ns lies beyond the int64 range (after the year 2262)");
            out.log_time_ns = static_cast<std::int64_t>(log_time);
            r.skip(8, "message record"); // publish time
            out.data = r.here();
            out.size = r.left();
            out.index = index_++;
            channel = id;
            return true;
        }
        std::uint16_t id;
        if (rec.op == kSchema) {
            McapContainer::Schema s = parse_schema(r, id);
            bag_.add_schema(id, std::move(s));
        } else if (rec.op == kChannel) {
            McapContainer::Channel c = parse_channel(r, id);
            bag_.add_channel(id, std::move(c));
            state_[id] = 0;
        }
        return false;
    }

    void enter_chunk(const Record &rec, bool force)
    {
        ++chunks_;
        chunk_offset_ = rec.offset;
        if (!every_ && !force)
            if (const McapContainer::ChunkChannels *index = bag_.chunk_channels()) {
                const auto it = index->find(rec.offset);
                if (it != index->end()) {
                    bool any = false;
                    for (std::uint16_t id : it->second)
                        any = any || wanted(id, rec.offset);
                    if (!any) { // the index says none of the topic's messages are here
                        skipped_ = true;
                        skipped_chunk_ = rec;
                        return;
                    }
                }
            }
        ByteReader r(rec.content, &bag_.path());
        r.skip(16, "chunk record"); // message start and end times
        const std::uint64_t size = r.u64("chunk record");
        const std::uint32_t crc = r.u32("chunk record");
        const std::string_view compression = r.string32("chunk compression");
        const std::uint64_t len = r.u64("chunk record");
        if (len > r.left())
            fail_at(bag_.path(), rec.offset, "truncated chunk (records of " + std::to_string(len) + " bytes, " +
                                                 std::to_string(r.left()) + " left)");
        const ByteSpan records = r.bytes(static_cast<std::size_t>(len), "chunk records");
        const std::string what = bag_.path() + ": chunk at offset " + std::to_string(rec.offset);
        ByteSpan plain;
        if (compression.empty()) {
            if (size != len)
                fail_at(bag_.path(), rec.offset, "uncompressed chunk of " + std::to_string(len) + " bytes claims " +
                                                     std::to_string(size));
            plain = records;
        } else {
            Codec codec;
            if (compression == "zstd")
                codec = Codec::zstd;
            else if (compression == "lz4")
                codec = Codec::lz4_frame;
            else
                fail_at(bag_.path(), rec.offset, "unknown chunk compression \"" + std::string(compression) + "\"");
            decompress(codec, records.data, records.size, size, buffer_, what, &budget_);
            // Offsets inside a decompressed chunk are reported as the chunk's.
            plain = ByteSpan{buffer_.data(), buffer_.size(), rec.offset};
        }
        if (crc != 0) {
            const std::uint32_t got = crc32_of(plain.data, plain.size);
            if (got != crc)
                fail_at(bag_.path(), rec.offset, "chunk CRC mismatch (stored " + hex32(crc) + ", computed " + hex32(got) + ")");
        }
        chunk_ = ByteReader(plain, &bag_.path());
        in_chunk_ = true;
    }

    // Chunks carry their own CRCs; the data section's is checked when the
    // messages lie outside chunks (and so are covered by nothing else).
    void check_data_crc(const Record &rec)
    {
        if (chunks_ != 0)
            return;
        ByteReader r(rec.content, &bag_.path());
        const std::uint32_t crc = r.left() >= 4 ? r.u32("data end record") : 0;
        if (crc == 0)
            return;
        const std::uint32_t got = crc32_of(bag_.file().data, static_cast<std::size_t>(rec.offset));
        if (got != crc)
            fail_at(bag_.path(), rec.offset, "data section CRC mismatch (stored " + hex32(crc) + ", computed " + hex32(got) + ")");
    }

    McapContainer &bag_;
    std::string topic_;
    bool every_;
    ByteReader top_;
    ByteReader chunk_{ByteSpan{}, nullptr};
    bool in_chunk_ = false;
    std::vector<std::uint8_t> buffer_;
    std::vector<std::uint8_t> state_; // per channel id: 0 unknown, 1 wanted, 2 not
    InflateBudget budget_; // this pass's
    bool skipped_ = false; // the last chunk was skipped by the index: skipped_chunk_
    Record skipped_chunk_{};
    std::vector<std::string> notes_;
    std::uint64_t index_ = 0, chunks_ = 0, chunk_offset_ = 0, last_offset_ = 0;
};

class McapCursor : public MessageCursor {
public:
    McapCursor(McapContainer &bag, const std::string &topic) : walker_(bag, topic, false) {}
    bool next(RawMessage &out) override
    {
        std::uint16_t channel;
        const bool more = walker_.next(out, channel);
        if (walker_.notes().size() != notes_.size())
            notes_ = walker_.notes();
        return more;
    }
    std::string position() const override { return walker_.position(); }

private:
    Walker walker_;
};

} // namespace

bool is_mcap(const std::uint8_t *data, std::size_t size)
{
    return size >= sizeof kMagic && std::memcmp(data, kMagic, sizeof kMagic) == 0;
}

McapContainer::McapContainer(ByteSpan file, std::string path) : file_(file), path_(std::move(path))
{
    if (!is_mcap(file_.data, file_.size))
        fail_at(path_, 0, "not an MCAP file (no magic)");
    ByteReader r(file_, &path_);
    r.seek(8);
    const Record header = next_record(r, "header record");
    if (header.op != kHeader)
        fail_at(path_, 8, "the first record is not a header (opcode " + std::to_string(header.op) + ")");
    data_end_ = file_.size;
    read_summary();
}

void McapContainer::read_summary()
{
    const std::size_t n = file_.size;
    if (n < 8 + kFooterRecord + 8 || std::memcmp(file_.data + n - 8, kMagic, 8) != 0)
        return; // no footer: an interrupted recording, read by walking
    const std::size_t footer = n - 8 - kFooterRecord;
    ByteReader f(file_.sub(footer, kFooterRecord), &path_);
    if (f.u8("footer") != kFooter || f.u64("footer") != 20)
        fail_at(path_, footer, "the trailing magic is not preceded by a footer record");
    const std::uint64_t summary_start = f.u64("footer");
    f.skip(8, "footer"); // summary offset section
    const std::uint32_t summary_crc = f.u32("footer");
    data_end_ = footer;
    if (summary_start == 0)
        return;
    if (summary_start < 8 || summary_start > footer)
        fail_at(path_, footer, "footer's summary start " + std::to_string(summary_start) + " lies outside the file");
    data_end_ = summary_start;
    if (summary_crc != 0) {
        const std::size_t covered = footer + 1 + 8 + 8 + 8 - static_cast<std::size_t>(summary_start);
        const std::uint32_t got = crc32_of(file_.data + summary_start, covered);
        if (got != summary_crc)
            fail_at(path_, summary_start, "summary CRC mismatch (stored " + hex32(summary_crc) + ", computed " + hex32(got) + ")");
    }
    ByteReader r(file_.sub(static_cast<std::size_t>(summary_start), footer - static_cast<std::size_t>(summary_start)), &path_);
    while (!r.at_end()) {
        const Record rec = next_record(r, "summary record");
        ByteReader c(rec.content, &path_);
        std::uint16_t id;
        switch (rec.op) {
        case kSchema: {
            Schema s = parse_schema(c, id);
            schemas_.emplace(id, std::move(s));
            break;
        }
        case kChannel: {
            Channel ch = parse_channel(c, id);
            channels_.emplace(id, std::move(ch));
            break;
        }
        case kChunkIndex: {
            c.skip(16, "chunk index");
            const std::uint64_t offset = c.u64("chunk index");
            c.skip(8, "chunk index"); // chunk length
            const std::uint32_t map_bytes = c.u32("chunk index");
            ByteReader m(c.bytes(map_bytes, "chunk index's message index offsets"), &path_);
            std::set<std::uint16_t> ids;
            while (!m.at_end()) {
                ids.insert(m.u16("message index offset"));
                m.skip(8, "message index offset");
            }
            // A chunk index without message indexes says nothing about which
            // channels the chunk holds: such chunks are always read.
            if (!ids.empty())
                chunk_channels_[offset] = std::move(ids);
            have_chunk_index_ = true;
            break;
        }
        case kStatistics: {
            c.skip(8 + 2 + 4 + 4 + 4 + 4 + 8 + 8, "statistics");
            const std::uint32_t map_bytes = c.u32("statistics");
            ByteReader m(c.bytes(map_bytes, "statistics' channel message counts"), &path_);
            // A message record takes 31 bytes or more once inflated, and a
            // pass inflates at most its budget (compression.hpp): a count
            // beyond that is not this file's, and the walk counts instead.
            const std::uint64_t most = (kPassBase + (kPassRatio + 1) * static_cast<std::uint64_t>(n)) / 31;
            bool plausible = true;
            while (!m.at_end()) {
                const std::uint16_t ch = m.u16("channel message count");
                counts_[ch] = m.u64("channel message count");
                plausible = plausible && counts_[ch] <= most;
            }
            have_counts_ = plausible;
            if (!plausible)
                counts_.clear();
            break;
        }
        default:
            break;
        }
    }
}

void McapContainer::count_by_scan()
{
    Walker w(*this, "", true);
    RawMessage m;
    std::uint16_t channel;
    std::map<std::uint16_t, std::pair<std::int64_t, std::int64_t>> times;
    while (w.next(m, channel)) {
        ++counts_[channel];
        auto [it, fresh] = times.try_emplace(channel, m.log_time_ns, m.log_time_ns);
        if (!fresh) {
            it->second.first = std::min(it->second.first, m.log_time_ns);
            it->second.second = std::max(it->second.second, m.log_time_ns);
        }
    }
    for (const auto &[id, t] : times)
        first_last_[id] = t;
    have_counts_ = true;
}

TopicInfo McapContainer::topic_of(std::uint16_t channel_id) const
{
    const Channel &ch = channels_.at(channel_id);
    TopicInfo t;
    t.name = ch.topic;
    t.format = ch.encoding == "ros1" ? WireFormat::ros1 : WireFormat::cdr;
    if (const auto s = schemas_.find(ch.schema_id); s != schemas_.end()) {
        t.type = s->second.name;
        t.schema_encoding = s->second.encoding;
        if (s->second.encoding == "ros2msg" || s->second.encoding == "ros1msg")
            t.definition = s->second.data;
    }
    if (const auto c = counts_.find(channel_id); c != counts_.end())
        t.messages = c->second;
    if (const auto f = first_last_.find(channel_id); f != first_last_.end()) {
        t.first_ns = f->second.first;
        t.last_ns = f->second.second;
    }
    t.message_encoding = ch.encoding;
    return t;
}

const std::vector<TopicInfo> &McapContainer::topics()
{
    if (topics_ready_)
        return topics_;
    // Statistics count channels; a summary that does not repeat every channel
    // record leaves some of them unnamed: then the walk finds them (and counts).
    bool unnamed = false;
    for (const auto &[id, n] : counts_)
        unnamed = unnamed || (n > 0 && channels_.find(id) == channels_.end());
    // A summary may repeat the channels but not their schemas (a writer's
    // repeatSchemas: false): a schema id that no summary record defines is
    // in the data section, which the walk reads (schemas resolve by id
    // wherever they stand; schema id 0 is "no schema").
    for (const auto &[id, ch] : channels_)
        unnamed = unnamed || (ch.schema_id != 0 && schemas_.find(ch.schema_id) == schemas_.end());
    if (unnamed) {
        counts_.clear();
        have_counts_ = false;
    }
    if (!have_counts_)
        count_by_scan();
    // One entry per topic name: several channels on one topic add up.
    for (const auto &[id, ch] : channels_) {
        TopicInfo t = topic_of(id);
        bool merged = false;
        for (TopicInfo &u : topics_)
            if (u.name == t.name) {
                u.messages += t.messages;
                merged = true;
            }
        if (!merged)
            topics_.push_back(std::move(t));
    }
    topics_ready_ = true;
    return topics_;
}

std::unique_ptr<MessageCursor> McapContainer::messages(const std::string &topic)
{
    return std::make_unique<McapCursor>(*this, topic);
}

} // namespace gyrf::core::bag
