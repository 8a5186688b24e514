// PNG files through libpng's simplified API (png_image), which handles errors without longjmp
// across C++ frames.

#include <lapdeform/mesh_io.h>
#include <lapdeform/render.h>

#include <png.h>

#include <cstring>
#include <ostream>
#include <string>

namespace lapdeform {

void write_png(const std::filesystem::path& path, const Image& image)
{
    const std::size_t pixels = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height);
    if (image.width <= 0 || image.height <= 0 || image.rgba.size() != pixels * 4)
        throw InvalidInput("the image is empty or its buffer is not width x height x 4 bytes");
    // Pictures are opaque: RGB takes a quarter less space than RGBA.
    std::vector<std::uint8_t> rgb(pixels * 3);
    for (std::size_t k = 0; k < pixels; ++k)
        std::memcpy(&rgb[3 * k], &image.rgba[4 * k], 3);

    png_image png{};
    png.version = PNG_IMAGE_VERSION;
    png.width = static_cast<png_uint_32>(image.width);
    png.height = static_cast<png_uint_32>(image.height);
    png.format = PNG_FORMAT_RGB;
    png_alloc_size_t size = 0;
    if (!png_image_write_to_memory(&png, nullptr, &size, 0, rgb.data(), 0, nullptr))
        throw IoError(printable(path.string()) + ": cannot encode PNG (" + png.message + ")");
    std::vector<char> bytes(size);
    if (!png_image_write_to_memory(&png, bytes.data(), &size, 0, rgb.data(), 0, nullptr))
        throw IoError(printable(path.string()) + ": cannot encode PNG (" + png.message + ")");
    write_atomically(path, [&](std::ostream& out) {
        out.write(bytes.data(), static_cast<std::streamsize>(size));
    });
}

Image read_png(const std::filesystem::path& path)
{
    png_image png{};
    png.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&png, path.c_str()))
        throw IoError(printable(path.string()) + ": cannot read PNG (" + png.message + ")");
    png.format = PNG_FORMAT_RGBA;
    Image image;
    image.width = static_cast<int>(png.width);
    image.height = static_cast<int>(png.height);
    image.rgba.resize(PNG_IMAGE_SIZE(png));
    if (!png_image_finish_read(&png, nullptr, image.rgba.data(), 0, nullptr))
    {
        const std::string message = png.message;
        png_image_free(&png);
        throw IoError(printable(path.string()) + ": cannot read PNG (" + message + ")");
    }
    return image;
}

}  // namespace lapdeform
