"""Hostile text: what a name, a caption or a line of a text file can hold."""

# A name or caption that is not what it seems: terminal escapes (set the
# title, clear the screen, forge a line), NUL, invalid UTF-8, XML-forbidden
# control characters, right-to-left override.
HOSTILE_STRINGS = (
    b"\x1b]0;pwned\x07",
    b"\x1b[2J\x1b[H",
    b"ok\rFAKE LINE: accuracy 100%",
    b"a\nFAKE LINE: accuracy 100%",
    b"nul\x00hidden",
    b"\xff\xfe invalid utf-8 \xc0\xaf",
    b"\xed\xa0\x80 surrogate",
    b"\x01\x02 xml-forbidden",
    b"\xe2\x80\xae reversed",
    b"\x9b31m C1 CSI",
    b"",
)

BOM = b"\xef\xbb\xbf"


def hostile_string(rng):
    return rng.choice(HOSTILE_STRINGS)


def line_ends(text, rng):
    """The same lines with CR-only, CRLF or mixed ends, or none at the end."""
    lines = text.split(b"\n")
    how = rng.choice(("cr", "crlf", "mixed", "no-final"))
    if how == "cr":
        return b"\r".join(lines), how
    if how == "crlf":
        return b"\r\n".join(lines), how
    if how == "mixed":
        return b"".join(line + rng.choice((b"\n", b"\r", b"\r\n")) for line in lines), how
    return text.rstrip(b"\n"), how


def hostile_text_file(lines, rng):
    """A text file of `lines` (bytes, no ends) made hostile in one way."""
    how = rng.choice(("bom", "line-ends", "nul", "invalid-utf8", "escape", "long-line", "empty-lines",
                      "only-empty", "no-lines"))
    text = b"\n".join(lines) + b"\n"
    if how == "bom":
        return BOM + text, how
    if how == "line-ends":
        data, ends = line_ends(text, rng)
        return data, "line ends " + ends
    if how in ("nul", "invalid-utf8", "escape"):
        piece = {"nul": b"\x00", "invalid-utf8": b"\xff\xc0\xaf", "escape": b"\x1b]0;pwned\x07\x1b[2J"}[how]
        i = rng.randrange(len(lines))
        lines = list(lines)
        lines[i] = lines[i][: len(lines[i]) // 2] + piece + lines[i][len(lines[i]) // 2:]
        return b"\n".join(lines) + b"\n", how
    if how == "long-line":
        size = rng.choice((1 << 16, 1 << 20, 8 << 20))
        i = rng.randrange(len(lines))
        lines = list(lines)
        lines[i] = lines[i] + b" " + b"x" * size
        return b"\n".join(lines) + b"\n", "a line of %d bytes" % size
    if how == "empty-lines":
        count = rng.choice((1000, 100000, 5000000))
        return text + b"\n" * count, "%d empty lines after" % count
    if how == "only-empty":
        count = rng.choice((1, 100000, 5000000))
        return b"\n" * count, "only %d empty lines" % count
    return b"", how
