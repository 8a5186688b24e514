#include "detail/font.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <cmath>
#include <cstdint>
#include <string>
#include <system_error>

namespace lapdeform::detail {

namespace {

constexpr char32_t kReplacement = 0xFFFD;

// FreeType measures in 26.6 fixed point; pixel boxes round outwards.
int pixels_up(FT_Pos v)
{
    return static_cast<int>((v + 63) >> 6);
}
int pixels_down(FT_Pos v)
{
    return static_cast<int>(v >> 6);
}
int pixels_nearest(FT_Pos v)
{
    return static_cast<int>((v + 32) >> 6);
}

}  // namespace

std::vector<char32_t> decode_utf8(std::string_view text)
{
    std::vector<char32_t> out;
    out.reserve(text.size());
    std::size_t i = 0;
    while (i < text.size())
    {
        const auto lead = static_cast<unsigned char>(text[i]);
        int length = 0;
        char32_t cp = 0;
        char32_t least = 0;  // the smallest code point of that length: below it, overlong
        if (lead < 0x80)
            length = 1, cp = lead;
        else if ((lead & 0xE0) == 0xC0)
            length = 2, cp = lead & 0x1F, least = 0x80;
        else if ((lead & 0xF0) == 0xE0)
            length = 3, cp = lead & 0x0F, least = 0x800;
        else if ((lead & 0xF8) == 0xF0)
            length = 4, cp = lead & 0x07, least = 0x10000;
        bool valid = length > 0 && i + length <= text.size();
        for (int k = 1; valid && k < length; ++k)
        {
            const auto next = static_cast<unsigned char>(text[i + k]);
            valid = (next & 0xC0) == 0x80;
            cp = (cp << 6) | (next & 0x3F);
        }
        valid = valid && cp >= least && cp <= 0x10FFFF && !(cp >= 0xD800 && cp <= 0xDFFF);
        out.push_back(valid ? cp : kReplacement);
        i += valid ? length : 1;
    }
    return out;
}

struct Font::Face
{
    FT_Library library = nullptr;
    FT_Face face = nullptr;
    int pixels = 0;  // the size last set on `face`

    ~Face()
    {
        if (face)
            FT_Done_Face(face);
        if (library)
            FT_Done_FreeType(library);
    }

    void set_size(int size)
    {
        if (size == pixels)
            return;
        FT_Set_Pixel_Sizes(face, 0, static_cast<FT_UInt>(size));
        pixels = size;
    }

    // Lays `text` out from `pen` (26.6 fixed point): each glyph, kerned against the one before,
    // is loaded with `flags` and handed to `place(slot, pen)` before the pen advances past it;
    // a glyph FreeType cannot load takes no space. \return the pen after the last glyph.
    template <class Place>
    FT_Pos lay_out(std::string_view text, FT_Pos pen, FT_Int32 flags, Place place)
    {
        FT_UInt previous = 0;
        for (const char32_t cp : decode_utf8(text))
        {
            const FT_UInt glyph = FT_Get_Char_Index(face, cp);
            if (previous && glyph && FT_HAS_KERNING(face))
            {
                FT_Vector kern{};
                FT_Get_Kerning(face, previous, glyph, FT_KERNING_DEFAULT, &kern);
                pen += kern.x;
            }
            previous = glyph;
            if (FT_Load_Glyph(face, glyph, flags) != 0)
                continue;
            place(face->glyph, pen);
            pen += face->glyph->advance.x;
        }
        return pen;
    }
};

Font::Font(const std::filesystem::path& file) : face_(std::make_unique<Face>()), file_(file)
{
    const std::string name = "the font " + quote(file.string());
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec))
        throw IoError(name + ": no such file (titles and colour bars are drawn with it; Debian "
                             "installs DejaVu Sans with fonts-dejavu-core)");
    if (FT_Init_FreeType(&face_->library) != 0)
        throw IoError(name + ": FreeType cannot start");
    const FT_Error error = FT_New_Face(face_->library, file.c_str(), 0, &face_->face);
    if (error == FT_Err_Unknown_File_Format)
        throw IoError(name + ": not a font format FreeType reads");
    if (error != 0)
        throw IoError(name + ": cannot be read (FreeType error " + std::to_string(error) + ")");
    if (!FT_IS_SCALABLE(face_->face))
        throw IoError(name + ": not a scalable (outline) font");
}

Font::~Font() = default;

int Font::line_height(int pixels)
{
    face_->set_size(pixels);
    const FT_Size_Metrics& m = face_->face->size->metrics;
    return pixels_up(m.ascender) - pixels_down(m.descender);
}

int Font::width(std::string_view text, int pixels)
{
    face_->set_size(pixels);
    return pixels_nearest(face_->lay_out(text, 0, FT_LOAD_TARGET_LIGHT, [](FT_GlyphSlot, FT_Pos) {}));
}

void Font::draw(Image& image, int x, int y, int pixels, std::string_view text, const Rgb& color)
{
    face_->set_size(pixels);
    const int baseline = y + pixels_up(face_->face->size->metrics.ascender);
    const auto blit = [&](FT_GlyphSlot slot, FT_Pos pen) {
        const FT_Bitmap& bitmap = slot->bitmap;
        const int left = pixels_nearest(pen) + slot->bitmap_left, top = baseline - slot->bitmap_top;
        for (int row = 0; row < static_cast<int>(bitmap.rows); ++row)
        {
            const int py = top + row;
            if (py < 0 || py >= image.height)
                continue;
            for (int col = 0; col < static_cast<int>(bitmap.width); ++col)
            {
                const int px = left + col;
                if (px < 0 || px >= image.width)
                    continue;
                const int coverage = bitmap.buffer[row * bitmap.pitch + col];
                if (coverage == 0)
                    continue;
                std::uint8_t* p =
                    &image.rgba[(static_cast<std::size_t>(py) * image.width + px) * 4];
                for (int c = 0; c < 3; ++c)
                    p[c] = static_cast<std::uint8_t>(
                        std::lround(p[c] + (color[c] - p[c]) * (coverage / 255.0)));
            }
        }
    };
    face_->lay_out(text, static_cast<FT_Pos>(x) * 64, FT_LOAD_RENDER | FT_LOAD_TARGET_LIGHT, blit);
}

}  // namespace lapdeform::detail
