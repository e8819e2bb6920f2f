#include "bag/rosbag1.hpp"

#include "bag/compression.hpp"

#include <cstring>

namespace gyrf::core::bag {

namespace {

constexpr char kVersionLine[] = "#ROSBAG V2.0\n";
constexpr std::size_t kVersionLength = sizeof kVersionLine - 1;
enum Op : std::uint8_t {
    kMessageData = 0x02,
    kBagHeader = 0x03,
    kIndexData = 0x04,
    kChunk = 0x05,
    kChunkInfo = 0x06,
    kConnection = 0x07,
};

// Header fields (name, value bytes), held in place: a record's header has a
// handful, and a map per message would allocate on the hot path.
struct Fields {
    static constexpr std::size_t kMax = 16;
    std::string_view names[kMax];
    ByteSpan values[kMax];
    std::size_t count = 0;

    const ByteSpan *find(std::string_view name) const
    {
        for (std::size_t i = 0; i < count; ++i)
            if (names[i] == name)
                return &values[i];
        return nullptr;
    }
};

// A record's header fields and its data.
struct Record {
    std::uint64_t offset = 0;
    Fields fields;
    ByteSpan data;
    int op = -1;

    ByteSpan field(const std::string &context, const char *name, std::size_t size) const
    {
        const ByteSpan *v = fields.find(name);
        if (v == nullptr)
            fail_at(context, offset, std::string("record (op ") + std::to_string(op) + ") has no \"" + name + "\" field");
        if (size != 0 && v->size != size)
            fail_at(context, offset, std::string("field \"") + name + "\" has " + std::to_string(v->size) +
                                         " bytes, expected " + std::to_string(size));
        return *v;
    }
    template <class T> T number(const std::string &context, const char *name) const
    {
        const ByteSpan b = field(context, name, sizeof(T));
        T v;
        std::memcpy(&v, b.data, sizeof v);
        return v;
    }
    std::string text(const std::string &context, const char *name) const
    {
        const ByteSpan b = field(context, name, 0);
        return {reinterpret_cast<const char *>(b.data), b.size};
    }
};

// Parses "name=value" fields of a header (a record's, or a connection's data).
Fields parse_fields(ByteReader &r, const char *what)
{
    Fields out;
    while (!r.at_end()) {
        if (out.count == Fields::kMax)
            fail_at(r.context(), r.offset(), std::string(what) + " with more than 16 fields");
        const std::uint64_t at = r.offset();
        const std::uint32_t len = r.u32(what);
        const ByteSpan f = r.bytes(len, what);
        const void *eq = std::memchr(f.data, '=', f.size);
        if (eq == nullptr)
            fail_at(r.context(), at, std::string(what) + " field without '='");
        const std::size_t name_len = static_cast<std::size_t>(static_cast<const std::uint8_t *>(eq) - f.data);
        out.names[out.count] = std::string_view(reinterpret_cast<const char *>(f.data), name_len);
        out.values[out.count++] = f.sub(name_len + 1, f.size - name_len - 1);
    }
    return out;
}

Record next_record(ByteReader &r)
{
    Record rec;
    rec.offset = r.offset();
    const std::uint32_t header_len = r.u32("record header length");
    ByteReader h(r.bytes(header_len, "record header"), &r.context());
    rec.fields = parse_fields(h, "record header");
    const std::uint32_t data_len = r.u32("record data length");
    rec.data = r.bytes(data_len, "record data");
    const ByteSpan *op = rec.fields.find("op");
    if (op == nullptr || op->size != 1)
        fail_at(r.context(), rec.offset, "record without a one-byte \"op\" field");
    rec.op = op->data[0];
    return rec;
}

Rosbag1Container::Connection parse_connection(const Record &rec, const std::string &context, std::uint32_t &id)
{
    id = rec.number<std::uint32_t>(context, "conn");
    ByteReader d(rec.data, &context);
    const auto fields = parse_fields(d, "connection header");
    auto get = [&](const char *name) {
        const ByteSpan *v = fields.find(name);
        if (v == nullptr)
            fail_at(context, rec.offset, std::string("connection ") + std::to_string(id) + " has no \"" + name + "\"");
        return std::string(reinterpret_cast<const char *>(v->data), v->size);
    };
    Rosbag1Container::Connection c;
    c.topic = rec.text(context, "topic");
    c.type = get("type");
    c.definition = get("message_definition");
    return c;
}

class Rosbag1Cursor : public MessageCursor {
public:
    Rosbag1Cursor(Rosbag1Container &bag, std::string topic, bool every)
        : bag_(bag), topic_(std::move(topic)), every_(every), top_(bag.file().sub(0, bag.data_end()), &bag.path()),
          budget_(bag.file().size)
    {
        top_.seek(bag.first_record());
    }

    bool next(RawMessage &out) override
    {
        std::uint32_t conn;
        return next(out, conn);
    }

    bool next(RawMessage &out, std::uint32_t &conn)
    {
        for (;;) {
            if (in_chunk_) {
                if (chunk_.at_end()) {
                    in_chunk_ = false;
                    continue;
                }
                const Record rec = next_record(chunk_);
                if (take(rec, out, conn))
                    return true;
                continue;
            }
            if (top_.at_end())
                return false;
            const Record rec = next_record(top_);
            last_offset_ = rec.offset;
            if (rec.op == kChunk) {
                skipped_ = false;
                enter_chunk(rec, false);
            } else if (rec.op == kIndexData && skipped_) {
                // The index data after a chunk the chunk info said lacked the
                // topic: when it lists the topic's messages there, the two
                // disagree and the chunk is read after all.
                const std::uint32_t id = rec.number<std::uint32_t>(bag_.path(), "conn");
                const std::uint32_t count = rec.number<std::uint32_t>(bag_.path(), "count");
                if (count > 0 && wanted(id, rec.offset)) {
                    notes_.push_back("chunk at offset " + std::to_string(skipped_chunk_.offset) +
                                     ": the index's chunk info lists none of " + topic_ + "'s messages, its index data " +
                                     std::to_string(count) + "; the chunk was read");
                    skipped_ = false;
                    enter_chunk(skipped_chunk_, true);
                }
            } else if (take(rec, out, conn)) {
                return true;
            }
        }
    }

    std::string position() const override
    {
        return (in_chunk_ ? "chunk at offset " : "record at offset ") + std::to_string(in_chunk_ ? chunk_offset_ : last_offset_);
    }

private:
    bool wanted(std::uint32_t id, std::uint64_t offset)
    {
        const auto it = bag_.connections().find(id);
        if (it == bag_.connections().end())
            fail_at(bag_.path(), offset, "message on connection " + std::to_string(id) + ", which no connection record defines");
        return every_ || it->second.topic == topic_;
    }

    bool take(const Record &rec, RawMessage &out, std::uint32_t &conn)
    {
        if (rec.op == kConnection) {
            std::uint32_t id;
            Rosbag1Container::Connection c = parse_connection(rec, bag_.path(), id);
            bag_.add_connection(id, std::move(c));
            return false;
        }
        if (rec.op != kMessageData)
            return false;
        const std::uint32_t id = rec.number<std::uint32_t>(bag_.path(), "conn");
        if (id != last_conn_) {
            last_wanted_ = wanted(id, rec.offset);
            last_conn_ = id;
        }
        if (!last_wanted_)
            return false;
        const ByteSpan t = rec.field(bag_.path(), "time", 8);
        std::uint32_t sec, nsec;
        std::memcpy(&sec, t.data, 4);
        std::memcpy(&nsec, t.data + 4, 4);
        out.log_time_ns = static_cast<std::int64_t>(sec) * 1000000000 + nsec;
        out.data = rec.data.data;
        out.size = rec.data.size;
        out.index = index_++;
        conn = id;
        return true;
    }

    void enter_chunk(const Record &rec, bool force)
    {
        chunk_offset_ = rec.offset;
        if (!every_ && !force)
            if (const auto *counts = bag_.chunk_counts()) {
                const auto it = counts->find(rec.offset);
                if (it != counts->end()) {
                    bool any = false;
                    for (const auto &[id, n] : it->second)
                        any = any || (n > 0 && wanted(id, rec.offset));
                    if (!any) {
                        skipped_ = true;
                        skipped_chunk_ = rec;
                        return;
                    }
                }
            }
        const std::string compression = rec.text(bag_.path(), "compression");
        const std::uint32_t size = rec.number<std::uint32_t>(bag_.path(), "size");
        ByteSpan plain;
        if (compression == "none") {
            if (size != rec.data.size)
                fail_at(bag_.path(), rec.offset, "uncompressed chunk of " + std::to_string(rec.data.size) + " bytes claims " +
                                                     std::to_string(size));
            plain = rec.data;
        } else {
            Codec codec;
            if (compression == "bz2")
                codec = Codec::bzip2;
            else if (compression == "lz4")
                codec = Codec::lz4_frame;
            else
                fail_at(bag_.path(), rec.offset, "unknown chunk compression \"" + compression + "\"");
            decompress(codec, rec.data.data, rec.data.size, size, buffer_,
                       bag_.path() + ": chunk at offset " + std::to_string(rec.offset), &budget_);
            plain = ByteSpan{buffer_.data(), buffer_.size(), rec.offset};
        }
        chunk_ = ByteReader(plain, &bag_.path());
        in_chunk_ = true;
        last_conn_ = UINT32_MAX;
    }

    Rosbag1Container &bag_;
    std::string topic_;
    bool every_;
    ByteReader top_;
    ByteReader chunk_{ByteSpan{}, nullptr};
    bool in_chunk_ = false;
    std::vector<std::uint8_t> buffer_;
    InflateBudget budget_; // this pass's
    bool skipped_ = false; // the last chunk was skipped by the index: skipped_chunk_
    Record skipped_chunk_;
    std::uint64_t index_ = 0, chunk_offset_ = 0, last_offset_ = 0;
    std::uint32_t last_conn_ = UINT32_MAX; // the connection last looked up, and whether it is wanted
    bool last_wanted_ = false;
};

} // namespace

bool is_rosbag1(const std::uint8_t *data, std::size_t size)
{
    return size >= kVersionLength && std::memcmp(data, kVersionLine, kVersionLength) == 0;
}

Rosbag1Container::Rosbag1Container(ByteSpan file, std::string path) : file_(file), path_(std::move(path))
{
    if (!is_rosbag1(file_.data, file_.size)) {
        if (file_.size >= 9 && std::memcmp(file_.data, "#ROSBAG V", 9) == 0)
            fail_at(path_, 0, "ROS bag of a format other than 2.0 (only 2.0 is read)");
        fail_at(path_, 0, "not a ROS 1 bag (no \"#ROSBAG V2.0\" line)");
    }
    ByteReader r(file_, &path_);
    r.seek(kVersionLength);
    const Record header = next_record(r);
    if (header.op != kBagHeader)
        fail_at(path_, kVersionLength, "the first record is not a bag header (op " + std::to_string(header.op) + ")");
    first_record_ = r.offset();
    const std::uint64_t index_pos = header.number<std::uint64_t>(path_, "index_pos");
    data_end_ = file_.size;
    if (index_pos != 0) {
        if (index_pos > file_.size)
            fail_at(path_, header.offset, "truncated bag: its index should start at offset " + std::to_string(index_pos) +
                                              ", the file has " + std::to_string(file_.size) + " bytes");
        if (index_pos < first_record_)
            fail_at(path_, header.offset, "index position " + std::to_string(index_pos) + " lies inside the bag header");
        data_end_ = index_pos;
        read_index(index_pos);
    }
}

void Rosbag1Container::read_index(std::uint64_t index_pos)
{
    ByteReader r(file_, &path_);
    r.seek(static_cast<std::size_t>(index_pos));
    while (!r.at_end()) {
        const Record rec = next_record(r);
        if (rec.op == kConnection) {
            std::uint32_t id;
            Connection c = parse_connection(rec, path_, id);
            connections_.emplace(id, std::move(c));
        } else if (rec.op == kChunkInfo) {
            const std::uint64_t pos = rec.number<std::uint64_t>(path_, "chunk_pos");
            const std::uint32_t count = rec.number<std::uint32_t>(path_, "count");
            ByteReader d(rec.data, &path_);
            auto &per_conn = chunk_counts_[pos];
            for (std::uint32_t i = 0; i < count; ++i) {
                const std::uint32_t conn = d.u32("chunk info");
                per_conn[conn] += d.u32("chunk info");
            }
        }
    }
    indexed_ = true;
}

const std::vector<TopicInfo> &Rosbag1Container::topics()
{
    if (topics_ready_)
        return topics_;
    std::map<std::uint32_t, std::uint64_t> counts;
    std::map<std::uint32_t, std::pair<std::int64_t, std::int64_t>> times;
    if (indexed_) {
        for (const auto &[pos, per_conn] : chunk_counts_)
            for (const auto &[conn, n] : per_conn)
                counts[conn] += n;
    } else {
        Rosbag1Cursor scan(*this, "", true);
        RawMessage m;
        std::uint32_t conn;
        while (scan.next(m, conn)) {
            ++counts[conn];
            auto [it, fresh] = times.try_emplace(conn, m.log_time_ns, m.log_time_ns);
            if (!fresh) {
                it->second.first = std::min(it->second.first, m.log_time_ns);
                it->second.second = std::max(it->second.second, m.log_time_ns);
            }
        }
    }
    for (const auto &[id, c] : connections_) {
        TopicInfo *t = nullptr;
        for (TopicInfo &u : topics_)
            if (u.name == c.topic)
                t = &u;
        if (t == nullptr) {
            topics_.emplace_back();
            t = &topics_.back();
            t->name = c.topic;
            t->type = c.type;
            t->definition = c.definition;
            t->format = WireFormat::ros1;
            t->message_encoding = "ros1";
            t->schema_encoding = "ros1msg";
        }
        t->messages += counts[id];
        if (const auto it = times.find(id); it != times.end()) {
            t->first_ns = t->first_ns == 0 ? it->second.first : std::min(t->first_ns, it->second.first);
            t->last_ns = std::max(t->last_ns, it->second.second);
        }
    }
    topics_ready_ = true;
    return topics_;
}

std::unique_ptr<MessageCursor> Rosbag1Container::messages(const std::string &topic)
{
    return std::make_unique<Rosbag1Cursor>(*this, topic, false);
}

} // namespace gyrf::core::bag
