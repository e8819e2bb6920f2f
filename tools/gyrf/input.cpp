#include "input.hpp"

#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <unistd.h>

namespace gyrf_tool {

namespace {

std::string trim(const std::string &s)
{
    std::size_t b = 0, e = s.size();
    while (b < e && std::isspace(static_cast<unsigned char>(s[b])))
        ++b;
    while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1])))
        --e;
    std::string out = s.substr(b, e - b);
    // Quoted cells ("gx") lose their quotes.
    if (out.size() >= 2 && out.front() == '"' && out.back() == '"')
        out = out.substr(1, out.size() - 2);
    return out;
}

// Whole-cell number parse (strtod accepts "nan"/"inf"; the caller rejects them).
bool parse_number(const std::string &cell, double &out)
{
    if (cell.empty())
        return false;
    const char *begin = cell.c_str();
    char *end = nullptr;
    errno = 0;
    out = std::strtod(begin, &end);
    return end != begin && *end == '\0';
}

enum class Delim { comma, tab, semicolon, whitespace };

Delim detect_delimiter(const std::string &line)
{
    if (line.find(',') != std::string::npos)
        return Delim::comma;
    if (line.find('\t') != std::string::npos)
        return Delim::tab;
    if (line.find(';') != std::string::npos)
        return Delim::semicolon;
    return Delim::whitespace;
}

std::vector<std::string> split(const std::string &line, Delim d)
{
    std::vector<std::string> cells;
    if (d == Delim::whitespace) {
        std::size_t i = 0;
        while (i < line.size()) {
            while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i])))
                ++i;
            if (i >= line.size())
                break;
            std::size_t j = i;
            while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j])))
                ++j;
            cells.push_back(line.substr(i, j - i));
            i = j;
        }
        return cells;
    }
    const char c = d == Delim::comma ? ',' : d == Delim::tab ? '\t' : ';';
    std::size_t start = 0;
    for (;;) {
        const std::size_t pos = line.find(c, start);
        cells.push_back(trim(line.substr(start, pos == std::string::npos ? std::string::npos : pos - start)));
        if (pos == std::string::npos)
            break;
        start = pos + 1;
    }
    return cells;
}

// Line reader over zlib (reads plain and gzip files alike).
class LineReader {
public:
    explicit LineReader(const std::string &path) : path_(path)
    {
        if (path == "-") {
            const int fd = dup(STDIN_FILENO);
            file_ = fd >= 0 ? gzdopen(fd, "rb") : nullptr;
        } else {
            errno = 0;
            file_ = gzopen(path.c_str(), "rb");
        }
        if (!file_)
            throw InputError(path + ": cannot open: " + (errno ? std::strerror(errno) : "out of memory"));
    }
    ~LineReader()
    {
        if (file_)
            gzclose(file_);
    }
    LineReader(const LineReader &) = delete;
    LineReader &operator=(const LineReader &) = delete;

    // Next line without its end-of-line characters; false at end of file.
    bool next(std::string &line)
    {
        line.clear();
        char buf[8192];
        bool any = false;
        for (;;) {
            if (!gzgets(file_, buf, sizeof buf)) {
                int err = 0;
                const char *msg = gzerror(file_, &err);
                if (err != Z_OK && err != Z_STREAM_END)
                    throw InputError(path_ + ":" + std::to_string(number_ + 1) + ": " +
                                     (err == Z_ERRNO ? std::strerror(errno) : std::string("corrupt gzip data (") + msg + ")"));
                if (!gzeof(file_) && !any)
                    continue;
                break;
            }
            any = true;
            line += buf;
            if (!line.empty() && line.back() == '\n')
                break;
        }
        if (!any) {
            // gzgets hides truncation at the very end; ask zlib once more.
            int err = 0;
            const char *msg = gzerror(file_, &err);
            if (err != Z_OK && err != Z_STREAM_END)
                throw InputError(path_ + ": corrupt gzip data (" + std::string(msg) + ")");
            return false;
        }
        while (!line.empty() && (line.back() == '\n' || line.back() == '\r'))
            line.pop_back();
        ++number_;
        return true;
    }
    std::size_t number() const { return number_; }

private:
    std::string path_;
    gzFile file_ = nullptr;
    std::size_t number_ = 0;
};

bool is_all_digits(const std::string &s)
{
    return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
}

std::string lower(std::string s)
{
    for (char &c : s)
        c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

} // namespace

double parse_scale(const std::string &text)
{
    const std::size_t slash = text.find('/');
    double v = 0.0;
    if (slash == std::string::npos) {
        if (!parse_number(trim(text), v) || !std::isfinite(v) || v == 0.0)
            throw InputError("--scale: not a finite non-zero number: \"" + text + "\"");
        return v;
    }
    double num = 0.0, den = 0.0;
    if (!parse_number(trim(text.substr(0, slash)), num) || !parse_number(trim(text.substr(slash + 1)), den) ||
        !std::isfinite(num) || !std::isfinite(den) || den == 0.0 || num == 0.0)
        throw InputError("--scale: not a number or ratio like 1/131: \"" + text + "\"");
    return num / den;
}

Series read_series(const std::string &path, const std::string &column, double scale)
{
    Series s;
    s.file = path;
    LineReader reader(path);
    std::string line;
    Delim delim = Delim::comma;
    bool layout_known = false; // delimiter chosen, header (if any) read, column chosen
    bool preamble_allowed = true;
    std::vector<std::string> header;
    bool column_chosen = false;
    const std::string where = path + ":";

    auto choose_column = [&](const std::vector<std::string> &first_row, std::size_t line_no) {
        if (column.empty()) {
            for (std::size_t i = 0; i < first_row.size(); ++i) {
                double v = 0.0;
                if (parse_number(first_row[i], v)) {
                    s.column_index = i;
                    return;
                }
            }
            throw InputError(where + std::to_string(line_no) + ": no numeric column in the first data row");
        }
        if (is_all_digits(column)) {
            s.column_index = static_cast<std::size_t>(std::stoul(column));
            return;
        }
        for (std::size_t i = 0; i < header.size(); ++i)
            if (header[i] == column) {
                s.column_index = i;
                return;
            }
        std::string names;
        for (const auto &h : header)
            names += (names.empty() ? "" : ", ") + h;
        throw InputError(where + " no column named \"" + column + "\"" +
                         (header.empty() ? std::string(" (the file has no header row)") : " (columns: " + names + ")"));
    };

    auto take_row = [&](const std::vector<std::string> &cells, std::size_t line_no) {
        if (s.column_index >= cells.size())
            throw InputError(where + std::to_string(line_no) + ": missing column " + std::to_string(s.column_index) +
                             " (the row has " + std::to_string(cells.size()) + " field" +
                             (cells.size() == 1 ? "" : "s") + ")");
        const std::string &cell = cells[s.column_index];
        double v = 0.0;
        if (cell.empty())
            throw InputError(where + std::to_string(line_no) + ": empty cell in column " + s.column);
        if (!parse_number(cell, v))
            throw InputError(where + std::to_string(line_no) + ": not a number: \"" + cell + "\"");
        if (!std::isfinite(v))
            throw InputError(where + std::to_string(line_no) + ": not a finite number: \"" + cell + "\"");
        const double scaled = v * scale;
        if (!std::isfinite(scaled))
            throw InputError(where + std::to_string(line_no) + ": value overflows after --scale: \"" + cell + "\"");
        s.values.push_back(scaled);
        s.lines.push_back(line_no);
    };

    while (reader.next(line)) {
        const std::size_t line_no = reader.number();
        const std::string t = trim(line);
        if (t.empty() || t[0] == '#')
            continue;
        if (!layout_known) {
            delim = detect_delimiter(t);
            std::vector<std::string> cells = split(t, delim);
            double v0 = 0.0, v1 = 0.0;
            // `key,value` preamble lines come before the header/data (e.g. "Fs,100").
            if (preamble_allowed && cells.size() == 2 && !parse_number(cells[0], v0) && parse_number(cells[1], v1) &&
                delim != Delim::whitespace) {
                s.preamble[cells[0]] = cells[1];
                const std::string key = lower(cells[0]);
                if (key == "fs" || key == "rate" || key == "rate_hz" || key == "sample_rate" || key == "sampling_frequency")
                    s.rate_hz = v1;
                continue;
            }
            preamble_allowed = false;
            const bool is_header = std::any_of(cells.begin(), cells.end(), [](const std::string &c) {
                double v = 0.0;
                return !parse_number(c, v);
            });
            if (is_header && header.empty()) {
                header = cells;
                // A named column is found now; a default or an index waits for the first data row.
                if (!column.empty() && !is_all_digits(column)) {
                    choose_column({}, line_no);
                    column_chosen = true;
                }
                continue;
            }
            if (!column_chosen)
                choose_column(cells, line_no);
            column_chosen = layout_known = true;
            s.column = s.column_index < header.size() ? header[s.column_index]
                                                      : "column " + std::to_string(s.column_index);
            take_row(cells, line_no);
            continue;
        }
        take_row(split(t, delim), line_no);
    }
    if (s.values.empty())
        throw InputError(path + ": no data rows" + (header.empty() ? std::string() : " after the header"));
    return s;
}

} // namespace gyrf_tool
