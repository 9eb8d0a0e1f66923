/**
 * @file fields.h
 * @brief Field splitting and strict number parsing for sentence fields (ROS-free).
 *
 * Strict means the whole field must be the number: a field that strtod would half-read
 * ("12abc"), or that holds NaN, infinity or hex, is refused, so a corrupted sentence cannot
 * pass as a plausible value. Neither device sends those forms.
 */
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace marine_io {

/**
 * @brief Split @p body on @p sep, keeping empty fields ("A,,B" gives "A", "", "B").
 * @return at least one field; field 0 is the identifier of a sentence body.
 */
std::vector<std::string> splitFields(const std::string& body, char sep = ',');

/** @return @p s without leading and trailing spaces, tabs, CR and LF. */
std::string trim(const std::string& s);

/**
 * @brief Strict decimal parse: digits, sign, '.', exponent, nothing else, finite.
 * @return the value, or nullopt for empty, partial ("12abc"), NaN, infinite, hex or
 *         out-of-range input, or input with surrounding spaces.
 */
std::optional<double> parseDouble(const std::string& s);

/** @brief Strict base-10 integer parse (optional leading sign, whole string, fits in long). */
std::optional<long> parseInt(const std::string& s);

}  // namespace marine_io
