#pragma once
// The picture's text: UTF-8 strings rasterised by FreeType from a TrueType or OpenType font,
// blended into the image by their coverage (antialiased).

#include <lapdeform/render.h>

#include <filesystem>
#include <memory>
#include <string_view>
#include <vector>

namespace lapdeform::detail {

/// \return the Unicode code points of the UTF-8 text `text`; each byte that does not start a
///         well-formed sequence (a stray continuation byte, a truncated, overlong or surrogate
///         sequence) becomes U+FFFD, the replacement character.
std::vector<char32_t> decode_utf8(std::string_view text);

/// A font face loaded by FreeType. Not thread-safe: one per Renderer.
class Font
{
  public:
    /// \throw IoError naming `file` when it cannot be opened or read as a font.
    explicit Font(const std::filesystem::path& file);
    ~Font();
    Font(const Font&) = delete;
    Font& operator=(const Font&) = delete;

    const std::filesystem::path& file() const { return file_; }

    /// \return the height in pixels of a line of text at `pixels` per em (ascender to
    ///         descender), the box `draw` fills below its top.
    int line_height(int pixels);

    /// \return the advance in pixels of `text` (UTF-8) at `pixels` per em, kerning included.
    int width(std::string_view text, int pixels);

    /// Draws `text` (UTF-8) at `pixels` per em with the top of its line box at (x, y), clipped
    /// to the image. Characters the font lacks are drawn as its missing-glyph box.
    void draw(Image& image, int x, int y, int pixels, std::string_view text, const Rgb& color);

  private:
    struct Face;
    std::unique_ptr<Face> face_;
    std::filesystem::path file_;
};

}  // namespace lapdeform::detail
