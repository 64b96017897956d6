// User text as the host's messages echo it: one rule for every file name, token, image name, camera
// model name or SQLite message that reaches a terminal or a JSON line.
//
// What a terminal acts on, and so what may never reach it raw:
//  - C0 controls (U+0000-U+001F) and DEL: ESC starts a control sequence, CR and LF break the one-line
//    message, BEL rings;
//  - C1 controls (U+0080-U+009F, in UTF-8 the bytes C2 80 - C2 9F): a terminal that honours them reads
//    U+009B as CSI, the one-character form of ESC [, so "\u009B2J" clears the screen;
//  - bidirectional formatting (U+202A-U+202E embeddings and overrides, U+2066-U+2069 isolates, and the
//    marks U+200E, U+200F, U+061C): they reorder what is displayed, so a message can show a name other
//    than the bytes it holds (the "Trojan Source" class, CVE-2021-42574);
//  - the line and paragraph separators U+2028 and U+2029, which some terminals and viewers break lines at;
//  - bytes that are not UTF-8 (a lone continuation byte, a truncated or overlong sequence, an encoded
//    surrogate U+D800-U+DFFF, anything above U+10FFFF): shown as what the terminal's decoder guesses.
// Everything else is text and is shown as it is: a Japanese or accented file name stays readable.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace lmhls {

// `text` with everything above escaped: \n, \t and \r as such, other single bytes (controls, DEL, bytes
// that are not UTF-8) as \xNN, unsafe code points (C1, bidirectional formatting, separators) as \uNNNN,
// and a backslash doubled, so the escaped form cannot be mistaken for the input. A result reaching
// `max_chars` bytes is cut there, at a character boundary, and ends in "...".
std::string printable(std::string_view text, std::size_t max_chars = 80);

// `message` escaped by the same rule but with its backslashes kept and nothing cut: the last guard of a
// whole message (UserError applies it), a no-op on one whose user text has passed printable().
std::string terminal_line(std::string_view message);

// True when `line` is safe to print as one terminal line: valid UTF-8 holding none of the code points
// printable() escapes. printable()'s result always is; a message built from it and ASCII text too.
bool terminal_safe(std::string_view line);

}  // namespace lmhls
