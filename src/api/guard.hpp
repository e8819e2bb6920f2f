// The exception firewall of the C API. Every extern "C" entry point runs its
// body inside guard(): exceptions never cross the ABI; they become a status, and
// the handle (if any) keeps the message. The error path itself cannot throw:
// messages are copied into a fixed buffer.
#pragma once

#include "gyrf/gyrf-common.h"
#include "util/error.hpp"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <new>
#include <string>

namespace gyrf::api {

constexpr std::size_t kMessageSize = 512;

// Common header of every handle: a tag that tells handle types apart and a
// poisoned value after destroy, and the last-error message.
struct HandleBase {
    explicit HandleBase(std::uint32_t tag) : tag(tag) { message[0] = '\0'; }
    std::uint32_t tag;
    char message[kMessageSize];
};

constexpr std::uint32_t kTagAr = 0x67796172u;   // "gyar"
constexpr std::uint32_t kTagDead = 0xdeadbeefu;

// A number for a message (util/error.hpp): at most 10 significant digits.
using core::number_text;

inline void set_message(char *buf, const char *text) noexcept
{
    if (!buf)
        return;
    std::strncpy(buf, text, kMessageSize - 1);
    buf[kMessageSize - 1] = '\0';
}

// Copies text into a fixed field of a public struct, NUL-terminated; text
// that does not fit is cut and ends in "..." so it is never mistaken for whole.
inline void copy_cut(char *field, std::size_t size, const std::string &text) noexcept
{
    if (text.size() < size)
        std::snprintf(field, size, "%s", text.c_str());
    else
        std::snprintf(field, size, "%.*s...", static_cast<int>(size - 4), text.c_str());
}

inline gyrf_status status_of(core::ErrorKind kind) noexcept
{
    switch (kind) {
    case core::ErrorKind::invalid_argument: return GYRF_E_INVALID_ARG;
    case core::ErrorKind::not_enough_data: return GYRF_E_NOT_ENOUGH_DATA;
    case core::ErrorKind::bad_data: return GYRF_E_BAD_DATA;
    case core::ErrorKind::numerical: return GYRF_E_NUMERICAL;
    case core::ErrorKind::io: return GYRF_E_IO;
    case core::ErrorKind::unsupported: return GYRF_E_UNSUPPORTED;
    case core::ErrorKind::state: return GYRF_E_STATE;
    }
    return GYRF_E_INTERNAL;
}

// Rethrows the exception in flight and maps it. The single table of the firewall.
inline gyrf_status map_current_exception(char *message) noexcept
{
    try {
        throw;
    } catch (const core::Error &e) {
        set_message(message, e.what());
        return status_of(e.kind());
    } catch (const std::bad_alloc &) {
        set_message(message, "out of memory");
        return GYRF_E_NO_MEMORY;
    } catch (const std::exception &e) {
        set_message(message, e.what());
        return GYRF_E_INTERNAL;
    } catch (...) {
        set_message(message, "unknown internal error");
        return GYRF_E_INTERNAL;
    }
}

// Runs body() for a handle h of type H (derived from HandleBase, tag T).
template <std::uint32_t T, class H, class F>
gyrf_status guard(H *h, F &&body) noexcept
{
    if (h == nullptr)
        return GYRF_E_INVALID_ARG;
    if (h->tag != T)
        return GYRF_E_INVALID_ARG; // stale (destroyed) or foreign handle
    h->message[0] = '\0';
    try {
        body();
        return GYRF_OK;
    } catch (...) {
        return map_current_exception(h->message);
    }
}

// destroy(): NULL and stale handles are no-ops; the tag is poisoned before the
// memory goes, so a later use of the pointer is caught by guard() (in practice).
template <std::uint32_t T, class H>
void destroy_handle(H *h) noexcept
{
    if (h == nullptr || h->tag != T)
        return;
    h->tag = kTagDead;
    delete h;
}

// For calls that have no handle to keep a message in.
template <class F>
gyrf_status guard_stateless(F &&body) noexcept
{
    try {
        body();
        return GYRF_OK;
    } catch (...) {
        return map_current_exception(nullptr);
    }
}

// The integer a C caller passed for an enum parameter. C lets any int through,
// but in C++ loading an enum object outside its enumerators' range is undefined
// (UBSan flags it), so the shim copies the bytes instead of reading the enum.
template <class E>
int raw_enum(const E &value) noexcept
{
    static_assert(sizeof(E) == sizeof(int), "C enums are int-sized");
    int raw;
    std::memcpy(&raw, &value, sizeof raw);
    return raw;
}

[[noreturn]] inline void invalid(const std::string &what)
{
    core::fail(core::ErrorKind::invalid_argument, what);
}

inline void require_nonnull(const void *p, const char *name)
{
    if (p == nullptr)
        invalid(std::string("argument '") + name + "' is NULL");
}

// The C name functions of a family's descriptor table (core rows with `name`
// and `description`): NULL for no row; from_name stores the row's value
// (field `value` of the row, converted to the public enum E) or returns
// GYRF_E_INVALID_ARG, leaving *out alone, for no row or a NULL out.
template <class Row>
const char *row_name(const Row *row) noexcept
{
    return row ? row->name : nullptr;
}

template <class Row>
const char *row_description(const Row *row) noexcept
{
    return row ? row->description : nullptr;
}

template <class E, class Row, class V>
gyrf_status from_name(const Row *row, E *out, V Row::*value) noexcept
{
    if (row == nullptr || out == nullptr)
        return GYRF_E_INVALID_ARG;
    *out = static_cast<E>(row->*value);
    return GYRF_OK;
}

} // namespace gyrf::api
