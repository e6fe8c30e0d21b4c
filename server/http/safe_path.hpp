#pragma once
// Request paths to files without leaving a root directory: percent-decoding, segment checks, symlink-aware containment.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace nnm::http {

// text with its %-escapes decoded; nullopt for a malformed escape (a '%' not followed by two hex digits).
std::optional<std::string> percent_decode(std::string_view text);

// The origin form ("/api/models?x") of an absolute-form request target ("http://host:8080/api/models?x", which HTTP/1.1
// servers must accept, RFC 9112 3.2.2); any other target as it is.
std::string origin_form(std::string_view target);

// The decoded path segments of a request target's path (query dropped), or nullopt when a segment is unsafe:
// "." or "..", or it decodes to '/', '\\' or NUL, or holds a malformed %-escape. Empty segments (a//b, a trailing '/')
// are kept as "" so callers can tell "dir/" from "dir".
std::optional<std::vector<std::string>> decode_path_segments(std::string_view target);

// root / segments[0] / ... when that file exists and its canonical path (symlinks followed) stays under the canonical
// root; nullopt otherwise. Segments must come from decode_path_segments (no "..", no separators).
std::optional<std::filesystem::path> resolve_within(const std::filesystem::path& root, const std::vector<std::string>& segments);

// A path segment for a URL: unreserved characters as they are, everything else %-escaped.
std::string percent_encode_segment(std::string_view segment);

// Whether the canonical `path` lies at or below the canonical `root` (both must exist).
bool is_within(const std::filesystem::path& root, const std::filesystem::path& path);

}  // namespace nnm::http
