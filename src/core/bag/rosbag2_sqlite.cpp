#include "bag/rosbag2_sqlite.hpp"

#include "bag/compression.hpp"
#include "util/error.hpp"

#include <sqlite3.h>

#if GYRF_HAVE_ZSTD
#include <zstd.h>
#endif

#include <algorithm>
#include <map>
#include <set>

namespace gyrf::core::bag {

namespace {

struct DbCloser {
    void operator()(sqlite3 *db) const { sqlite3_close(db); }
};
struct StmtFinalizer {
    void operator()(sqlite3_stmt *s) const { sqlite3_finalize(s); }
};
using Db = std::unique_ptr<sqlite3, DbCloser>;
using Stmt = std::unique_ptr<sqlite3_stmt, StmtFinalizer>;

std::string column_text(sqlite3_stmt *s, int i)
{
    const unsigned char *t = sqlite3_column_text(s, i);
    return t ? reinterpret_cast<const char *>(t) : "";
}

class SqliteContainer;

class SqliteCursor : public MessageCursor {
public:
    SqliteCursor(const std::string &path, sqlite3 *db, const std::string &topic, bool compressed, std::uint64_t file_bytes)
        : path_(path), compressed_(compressed), budget_(file_bytes)
    {
        sqlite3_stmt *raw = nullptr;
        // rosbag2 replays in timestamp order; the id breaks ties in insertion
        // order. Every topics row of the name counts (a bag may repeat one).
        if (sqlite3_prepare_v2(db,
                               "SELECT timestamp, data FROM messages WHERE topic_id IN (SELECT id FROM topics WHERE name = ?) "
                               "ORDER BY timestamp, id",
                               -1, &raw, nullptr) != SQLITE_OK)
            fail(ErrorKind::bad_data, path_ + ": not a rosbag2 database (" + sqlite3_errmsg(db) + ")");
        stmt_.reset(raw);
        sqlite3_bind_text(raw, 1, topic.data(), static_cast<int>(topic.size()), SQLITE_TRANSIENT);
        db_ = db;
    }

    bool next(RawMessage &out) override
    {
        if (done_)
            return false; // a finished statement would start over when stepped again
        const int rc = sqlite3_step(stmt_.get());
        if (rc == SQLITE_DONE) {
            done_ = true;
            return false;
        }
        if (rc != SQLITE_ROW)
            fail(ErrorKind::bad_data, path_ + ": message " + std::to_string(index_) + ": " + sqlite3_errmsg(db_));
        out.log_time_ns = sqlite3_column_int64(stmt_.get(), 0);
        const auto *data = static_cast<const std::uint8_t *>(sqlite3_column_blob(stmt_.get(), 1));
        const std::size_t size = static_cast<std::size_t>(sqlite3_column_bytes(stmt_.get(), 1));
        out.index = index_++;
        if (!compressed_) {
            out.data = data;
            out.size = size;
            return true;
        }
#if GYRF_HAVE_ZSTD
        const unsigned long long plain = ZSTD_getFrameContentSize(data, size);
        if (plain == ZSTD_CONTENTSIZE_ERROR || plain == ZSTD_CONTENTSIZE_UNKNOWN)
            fail(ErrorKind::bad_data, path_ + ": message " + std::to_string(out.index) + ": not a zstd frame with its size");
        decompress(Codec::zstd, data, size, plain, buffer_, path_ + ": message " + std::to_string(out.index), &budget_);
        out.data = buffer_.data();
        out.size = buffer_.size();
        return true;
#else
        fail(ErrorKind::unsupported, path_ + ": zstd-compressed messages, and this libgyrf was built without zstd");
#endif
    }
    std::string position() const override { return "message " + std::to_string(index_ == 0 ? 0 : index_ - 1); }

private:
    std::string path_;
    Stmt stmt_;
    sqlite3 *db_ = nullptr;
    bool compressed_;
    bool done_ = false;
    std::uint64_t index_ = 0;
    std::vector<std::uint8_t> buffer_;
    InflateBudget budget_;
};

class SqliteContainer : public Container {
public:
    SqliteContainer(std::string path, bool compressed, std::uint64_t file_bytes)
        : path_(std::move(path)), compressed_(compressed), file_bytes_(file_bytes)
    {
        sqlite3 *raw = nullptr;
        const int rc = sqlite3_open_v2(path_.c_str(), &raw, SQLITE_OPEN_READONLY, nullptr);
        db_.reset(raw);
        if (rc != SQLITE_OK)
            fail(ErrorKind::io, path_ + ": cannot open (" + (raw ? sqlite3_errmsg(raw) : "out of memory") + ")");
        read_topics();
    }

    const char *format_name() const override { return "ROS 2 SQLite bag"; }
    const std::string &path() const override { return path_; }
    const std::vector<TopicInfo> &topics() override { return topics_; }

    std::unique_ptr<MessageCursor> messages(const std::string &topic) override
    {
        const auto it = types_.find(topic);
        if (it == types_.end())
            fail(ErrorKind::invalid_argument, path_ + ": no topic " + topic);
        if (it->second.size() > 1)
            fail(ErrorKind::bad_data, path_ + ": the topics table gives " + topic + " " + std::to_string(it->second.size()) +
                                          " types (" + *it->second.begin() + ", " + *std::next(it->second.begin()) + ")");
        return std::make_unique<SqliteCursor>(path_, db_.get(), topic, compressed_, file_bytes_);
    }

private:
    Stmt prepare(const char *sql) const
    {
        sqlite3_stmt *raw = nullptr;
        if (sqlite3_prepare_v2(db_.get(), sql, -1, &raw, nullptr) != SQLITE_OK)
            fail(ErrorKind::bad_data, path_ + ": not a rosbag2 database (" + sqlite3_errmsg(db_.get()) + ")");
        return Stmt(raw);
    }

    void read_topics()
    {
        // The tables read must be tables: a view can be anything, a
        // recursive one a query that never returns.
        {
            const Stmt kinds = prepare("SELECT name, type FROM sqlite_master WHERE name IN ('topics', 'messages')");
            std::map<std::string, std::string> kind;
            while (sqlite3_step(kinds.get()) == SQLITE_ROW)
                kind[column_text(kinds.get(), 0)] = column_text(kinds.get(), 1);
            for (const char *table : {"topics", "messages"}) {
                const auto k = kind.find(table);
                if (k == kind.end())
                    fail(ErrorKind::bad_data, path_ + ": not a rosbag2 database (no " + table + " table)");
                if (k->second != "table")
                    fail(ErrorKind::bad_data, path_ + ": not a rosbag2 database (its " + table + " is a " + k->second +
                                                  ", not a table)");
            }
        }
        std::map<std::string, std::pair<std::string, std::string>> definitions; // type -> (encoding, text)
        {
            const Stmt has = prepare("SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = 'message_definitions'");
            if (sqlite3_step(has.get()) == SQLITE_ROW && sqlite3_column_int(has.get(), 0) == 1) {
                const Stmt defs = prepare("SELECT topic_type, encoding, encoded_message_definition FROM message_definitions");
                while (sqlite3_step(defs.get()) == SQLITE_ROW)
                    definitions[column_text(defs.get(), 0)] = {column_text(defs.get(), 1), column_text(defs.get(), 2)};
            }
        }
        std::map<std::int64_t, TopicInfo> by_id;
        const Stmt t = prepare("SELECT id, name, type, serialization_format FROM topics ORDER BY id");
        int rc;
        while ((rc = sqlite3_step(t.get())) == SQLITE_ROW) {
            TopicInfo info;
            const std::int64_t id = sqlite3_column_int64(t.get(), 0);
            info.name = column_text(t.get(), 1);
            info.type = column_text(t.get(), 2);
            info.message_encoding = column_text(t.get(), 3);
            info.format = info.message_encoding == "ros1" ? WireFormat::ros1 : WireFormat::cdr;
            if (const auto d = definitions.find(info.type); d != definitions.end() && d->second.first == "ros2msg" &&
                                                            !d->second.second.empty()) {
                info.schema_encoding = "ros2msg";
                info.definition = d->second.second;
            }
            types_[info.name].insert(info.type);
            by_id[id] = std::move(info);
        }
        if (rc != SQLITE_DONE)
            fail(ErrorKind::bad_data, path_ + ": reading the topics table: " + sqlite3_errmsg(db_.get()));
        const Stmt c = prepare("SELECT topic_id, count(*), min(timestamp), max(timestamp) FROM messages GROUP BY topic_id");
        while ((rc = sqlite3_step(c.get())) == SQLITE_ROW) {
            const auto it = by_id.find(sqlite3_column_int64(c.get(), 0));
            if (it == by_id.end())
                continue; // messages of a topic the topics table lacks cannot be typed
            it->second.messages = static_cast<std::uint64_t>(sqlite3_column_int64(c.get(), 1));
            it->second.first_ns = sqlite3_column_int64(c.get(), 2);
            it->second.last_ns = sqlite3_column_int64(c.get(), 3);
        }
        if (rc != SQLITE_DONE)
            fail(ErrorKind::bad_data, path_ + ": reading the messages table: " + sqlite3_errmsg(db_.get()));
        // One entry per topic name: rows repeating a name add up (their
        // messages are read together, in time order).
        for (auto &[id, info] : by_id) {
            TopicInfo *same = nullptr;
            for (TopicInfo &u : topics_)
                if (u.name == info.name)
                    same = &u;
            if (!same) {
                topics_.push_back(std::move(info));
                continue;
            }
            if (info.messages > 0) {
                same->first_ns = same->messages == 0 ? info.first_ns : std::min(same->first_ns, info.first_ns);
                same->last_ns = std::max(same->last_ns, info.last_ns);
            }
            same->messages += info.messages;
        }
    }

    std::string path_;
    bool compressed_;
    Db db_;
    std::vector<TopicInfo> topics_;
    std::uint64_t file_bytes_;
    std::map<std::string, std::set<std::string>> types_; // topic name -> the types its rows give
};

} // namespace

std::unique_ptr<Container> open_rosbag2_sqlite(const std::string &db3_path, bool compressed_messages, std::uint64_t file_bytes)
{
    return std::make_unique<SqliteContainer>(db3_path, compressed_messages, file_bytes);
}

} // namespace gyrf::core::bag
