#include "bag/open_bag.hpp"

#include "bag/bag_formats.hpp"
#include "bag/imu_reader.hpp"
#include "bag/mcap.hpp"
#include "bag/rosbag1.hpp"
#include "bag/ulog_container.hpp"
#include "bag/dataflash_container.hpp"
#include "util/error.hpp"

#if GYRF_HAVE_ROSBAG2
#include "bag/rosbag2_sqlite.hpp"
#endif

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <climits>
#include <fstream>
#include <set>
#include <sstream>

namespace gyrf::core::bag {

namespace {

// A read-only memory map of a whole file: the parsers read records in place,
// and the kernel pages hours of data in as the walk reaches them.
class MappedFile {
public:
    explicit MappedFile(const std::string &path)
    {
        // O_NONBLOCK: opening a FIFO must not wait for a writer (it is
        // refused as not a regular file just below).
        const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
        if (fd < 0)
            fail(ErrorKind::io, path + ": " + std::strerror(errno));
        struct stat st {};
        if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
            ::close(fd);
            fail(ErrorKind::io, path + ": not a regular file");
        }
        size_ = static_cast<std::size_t>(st.st_size);
        if (size_ > 0) {
            void *p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd, 0);
            if (p == MAP_FAILED) {
                const int e = errno;
                ::close(fd);
                fail(ErrorKind::io, path + ": cannot map: " + std::strerror(e));
            }
            ::madvise(p, size_, MADV_SEQUENTIAL);
            data_ = static_cast<const std::uint8_t *>(p);
        }
        ::close(fd);
    }
    ~MappedFile()
    {
        if (data_)
            ::munmap(const_cast<std::uint8_t *>(data_), size_);
    }
    MappedFile(const MappedFile &) = delete;
    MappedFile &operator=(const MappedFile &) = delete;
    ByteSpan span() const { return {data_, size_, 0}; }

private:
    const std::uint8_t *data_ = nullptr;
    std::size_t size_ = 0;
};

// A container over a mapped file, keeping the mapping alive.
template <class Inner> class MappedContainer : public Container {
public:
    explicit MappedContainer(const std::string &path) : file_(path), inner_(file_.span(), path) {}
    const char *format_name() const override { return inner_.format_name(); }
    const std::string &path() const override { return inner_.path(); }
    const std::vector<TopicInfo> &topics() override { return inner_.topics(); }
    std::unique_ptr<MessageCursor> messages(const std::string &topic) override { return inner_.messages(topic); }
    std::unique_ptr<ImuStream> own_imu_stream(const std::string &topic) override { return inner_.own_imu_stream(topic); }
    bool parameter(const std::string &name, double &value) const override { return inner_.parameter(name, value); }

private:
    MappedFile file_;
    Inner inner_;
};

// The files of a split bag, one after the other: topics by name with their
// counts added, messages file by file.
class ChainContainer : public Container {
public:
    ChainContainer(std::string path, std::vector<std::unique_ptr<Container>> parts) : path_(std::move(path)), parts_(std::move(parts))
    {
        for (const auto &p : parts_)
            for (const TopicInfo &t : p->topics()) {
                TopicInfo *same = nullptr;
                for (TopicInfo &u : topics_)
                    if (u.name == t.name)
                        same = &u;
                if (same == nullptr) {
                    topics_.push_back(t);
                    continue;
                }
                if (t.messages > 0)
                    same->first_ns = same->messages == 0 ? t.first_ns : std::min(same->first_ns, t.first_ns);
                same->last_ns = std::max(same->last_ns, t.last_ns);
                same->messages += t.messages;
                if (same->definition.empty())
                    same->definition = t.definition;
            }
    }
    const char *format_name() const override { return parts_.front()->format_name(); }
    const std::string &path() const override { return path_; }
    const std::vector<TopicInfo> &topics() override { return topics_; }
    std::unique_ptr<MessageCursor> messages(const std::string &topic) override
    {
        return std::make_unique<Cursor>(*this, topic);
    }

private:
    class Cursor : public MessageCursor {
    public:
        Cursor(ChainContainer &c, std::string topic) : c_(c), topic_(std::move(topic)) {}
        bool next(RawMessage &out) override
        {
            for (;;) {
                if (!cur_) {
                    if (part_ == c_.parts_.size())
                        return false;
                    Container &p = *c_.parts_[part_++];
                    bool has = false;
                    for (const TopicInfo &t : p.topics())
                        has = has || t.name == topic_;
                    if (!has)
                        continue;
                    cur_ = p.messages(topic_);
                    where_ = p.path();
                }
                if (cur_->next(out)) {
                    out.index = index_++;
                    return true;
                }
                for (const std::string &n : cur_->notes())
                    notes_.push_back(where_ + ": " + n);
                cur_.reset();
            }
        }
        std::string position() const override { return where_ + (cur_ ? ", " + cur_->position() : ""); }

    private:
        ChainContainer &c_;
        std::string topic_;
        std::size_t part_ = 0;
        std::unique_ptr<MessageCursor> cur_;
        std::string where_;
        std::uint64_t index_ = 0;
    };

    std::string path_;
    std::vector<std::unique_ptr<Container>> parts_;
    std::vector<TopicInfo> topics_;
};

bool is_dir(const std::string &path)
{
    struct stat st {};
    return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

// What a path is when it is not a regular file, for messages.
const char *kind_of(mode_t m)
{
    if (S_ISDIR(m))
        return "a directory";
    if (S_ISFIFO(m))
        return "a FIFO";
    if (S_ISCHR(m) || S_ISBLK(m))
        return "a device";
    if (S_ISSOCK(m))
        return "a socket";
    return "not a regular file";
}

// A regular file opened for reading, or Error(io) naming it: FIFOs, devices
// and directories are refused by what they are (a FIFO would block, a
// device such as /dev/zero never end). `listed` names where the path came
// from ("listed in F") for the message.
class RegularFile {
public:
    RegularFile(const std::string &path, const std::string &listed)
    {
        const std::string from = listed.empty() ? "" : " (" + listed + ")";
        fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
        if (fd_ < 0)
            fail(ErrorKind::io, path + ": " + std::strerror(errno) + from);
        struct stat st {};
        if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
            const std::string what = ::fstat(fd_, &st) == 0 ? kind_of(st.st_mode) : std::strerror(errno);
            ::close(fd_);
            fail(ErrorKind::io, path + ": " + what + ", not a regular file" + from);
        }
        size_ = static_cast<std::uint64_t>(st.st_size);
    }
    ~RegularFile() { ::close(fd_); }
    RegularFile(const RegularFile &) = delete;
    RegularFile &operator=(const RegularFile &) = delete;
    std::uint64_t size() const { return size_; }
    // Up to n bytes from the start (fewer when the file is shorter).
    std::string head(std::size_t n) const
    {
        std::string out(n, '\0');
        std::size_t got = 0;
        while (got < n) {
            const ssize_t r = ::pread(fd_, out.data() + got, n - got, static_cast<off_t>(got));
            if (r < 0 && errno == EINTR)
                continue;
            if (r <= 0)
                break;
            got += static_cast<std::size_t>(r);
        }
        out.resize(got);
        return out;
    }

private:
    int fd_ = -1;
    std::uint64_t size_ = 0;
};

// What a ROS 2 bag folder's metadata.yaml says about its files. Read by a
// line scan of the few keys needed, not a YAML library: rosbag2 writes this
// file itself in a fixed block layout (rosbag2_storage's metadata_io), and
// the keys read are plain scalars and one list of plain scalars.
struct BagMetadata {
    std::string storage;                 // "sqlite3", "mcap"
    std::vector<std::string> files;      // relative_file_paths
    std::string compression_format, compression_mode;
};

std::string yaml_scalar(std::string v)
{
    while (!v.empty() && (v.back() == ' ' || v.back() == '\r'))
        v.pop_back();
    std::size_t a = 0;
    while (a < v.size() && v[a] == ' ')
        ++a;
    v = v.substr(a);
    if (v.size() >= 2 && (v.front() == '"' || v.front() == '\'') && v.back() == v.front())
        v = v.substr(1, v.size() - 2);
    return v;
}

// rosbag2's metadata is kilobytes (a few lines per topic and file).
constexpr std::size_t kMaxMetadataBytes = std::size_t{16} << 20;

BagMetadata read_metadata(const std::string &file)
{
    const RegularFile f(file, "");
    if (f.size() > kMaxMetadataBytes)
        fail(ErrorKind::bad_data, file + ": " + std::to_string(f.size()) + " bytes (a bag's metadata.yaml is kilobytes; the "
                                         "limit is 16 MiB)");
    std::istringstream in(f.head(static_cast<std::size_t>(f.size())));
    BagMetadata m;
    std::string line;
    bool in_files = false;
    std::size_t files_indent = 0;
    while (std::getline(in, line)) {
        const std::size_t indent = line.find_first_not_of(' ');
        if (indent == std::string::npos)
            continue;
        const std::string body = line.substr(indent);
        if (in_files) {
            if (body.compare(0, 2, "- ") == 0 && indent >= files_indent) {
                m.files.push_back(yaml_scalar(body.substr(2)));
                continue;
            }
            in_files = false;
        }
        auto take = [&](const char *key, std::string &out) {
            const std::size_t n = std::strlen(key);
            if (body.compare(0, n, key) != 0)
                return false;
            out = yaml_scalar(body.substr(n));
            return true;
        };
        if (take("storage_identifier:", m.storage) || take("compression_format:", m.compression_format) ||
            take("compression_mode:", m.compression_mode))
            continue;
        if (body.compare(0, 19, "relative_file_paths") == 0) {
            in_files = true;
            files_indent = indent;
        }
    }
    return m;
}

std::unique_ptr<Container> open_file(const std::string &path, bool compressed_messages, const std::string &listed)
{
    std::string head;
    std::uint64_t size;
    {
        const RegularFile f(path, listed);
        head = f.head(16);
        size = f.size();
    }
    const auto *h = reinterpret_cast<const std::uint8_t *>(head.data());
    if (const BagFormatInfo *f = bag_format_of(h, head.size())) {
        if (!f->built)
            fail(ErrorKind::unsupported,
                 path + ": " + f->a_file + ", and this libgyrf was built without " + f->feature + " support");
        const std::string name = f->name;
        if (name == "ulog")
            return std::make_unique<MappedContainer<UlogContainer>>(path);
        if (name == "dataflash")
            return std::make_unique<MappedContainer<DataflashContainer>>(path);
#if GYRF_HAVE_MCAP
        if (name == "mcap")
            return std::make_unique<MappedContainer<McapContainer>>(path);
#endif
#if GYRF_HAVE_ROSBAG1
        if (name == "ros1")
            return std::make_unique<MappedContainer<Rosbag1Container>>(path);
#endif
#if GYRF_HAVE_ROSBAG2
        if (name == "ros2-sqlite")
            return open_rosbag2_sqlite(path, compressed_messages, size);
#endif
    }
    (void)compressed_messages;
    (void)size;
    if (head.size() >= 4 && static_cast<unsigned char>(head[0]) == 0x28 && static_cast<unsigned char>(head[1]) == 0xb5 &&
        static_cast<unsigned char>(head[2]) == 0x2f && static_cast<unsigned char>(head[3]) == 0xfd)
        fail(ErrorKind::unsupported, path + ": a zstd-compressed file (a rosbag2 bag compressed per file): decompress it "
                                            "first (zstd -d)");
    if (head.empty())
        fail(ErrorKind::bad_data, path + ": empty file");
    fail(ErrorKind::bad_data, path + ": not a bag (neither MCAP, ROS 1 bag 2.0, SQLite nor PX4 ULog)");
}

} // namespace

std::string RawMessage::where() const { return "message " + std::to_string(index); }

std::unique_ptr<ImuStream> Container::own_imu_stream(const std::string &topic)
{
    (void)topic;
    return nullptr;
}

std::unique_ptr<ImuStream> open_imu_stream(Container &bag, const std::string &topic, const std::string &field)
{
    if (std::unique_ptr<ImuStream> own = bag.own_imu_stream(topic)) {
        if (!field.empty())
            fail(ErrorKind::invalid_argument, bag.path() + ": field=" + field + ": a " + bag.format_name() +
                                                  " topic has its fields fixed (choose the topic instead)");
        return own;
    }
    return std::make_unique<ImuReader>(bag, topic, field);
}

std::unique_ptr<Container> open_bag(const std::string &path)
{
    if (!is_dir(path)) {
        return open_file(path, false, "");
    }
    const std::string meta = path + "/metadata.yaml";
    const BagMetadata m = read_metadata(meta);
    if (m.files.empty())
        fail(ErrorKind::bad_data, meta + ": lists no relative_file_paths");
    const bool per_message = m.compression_mode == "MESSAGE" || m.compression_mode == "message";
    if (!m.compression_format.empty() && m.compression_format != "zstd")
        fail(ErrorKind::unsupported, meta + ": compression_format " + m.compression_format + " (only zstd is known)");
    // Each listed file must lie inside the folder (no absolute path, no
    // "..", no symlink leading out) and is read once however often listed.
    char root_real[PATH_MAX];
    if (!::realpath(path.c_str(), root_real))
        fail(ErrorKind::io, path + ": " + std::strerror(errno));
    const std::string root = root_real;
    std::set<std::string> seen;
    std::vector<std::unique_ptr<Container>> parts;
    for (const std::string &f : m.files) {
        const std::string listed = "listed in " + meta;
        if (f.empty() || f[0] == '/' || f == ".." || f.compare(0, 3, "../") == 0 || f.find("/../") != std::string::npos ||
            (f.size() >= 3 && f.compare(f.size() - 3, 3, "/..") == 0))
            fail(ErrorKind::bad_data, meta + ": relative_file_paths entry \"" + f + "\" leads outside the bag folder");
        const std::string file = path + "/" + f;
        char real[PATH_MAX];
        if (!::realpath(file.c_str(), real))
            fail(ErrorKind::io, file + ": " + std::strerror(errno) + " (" + listed + ")");
        const std::string r = real;
        if (r.compare(0, root.size() + 1, root + "/") != 0)
            fail(ErrorKind::bad_data, meta + ": relative_file_paths entry \"" + f + "\" resolves to " + r +
                                          ", outside the bag folder");
        if (!seen.insert(r).second)
            continue;
        parts.push_back(open_file(file, per_message && !m.compression_format.empty(), listed));
    }
    if (parts.size() == 1)
        return std::move(parts.front());
    return std::make_unique<ChainContainer>(path, std::move(parts));
}

} // namespace gyrf::core::bag
