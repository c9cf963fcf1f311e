// Writing output files safely: to a temporary file beside the
// target, renamed over it only when complete, so a reader never sees half a
// file and a failed write leaves nothing behind.
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>

namespace hush {

// A hidden temporary path in the directory of `target`, with the same
// extension (OpenCV picks the format by it): ".<name>.<pid>.partial<ext>".
std::filesystem::path PartialPath(const std::filesystem::path& target);

// Renames `partial` to `target` (replacing it). Throws std::runtime_error
// naming both and the reason when the rename fails; `partial` is removed then.
void CommitPartial(const std::filesystem::path& partial, const std::filesystem::path& target);

// Writes an 8-bit BGR (or BGRA) image as a PNG to `path` (temp + rename).
// Throws std::invalid_argument when the image is empty or `path` does not end
// in .png, std::runtime_error naming the path and the reason (the system's
// error text, e.g. "No space left on device") when the write fails.
void WritePng(const std::filesystem::path& path, const cv::Mat& image);

// Checks a PNG that another library wrote at `written` (PLplot's cairo, which
// reports no write error) before it is committed as `target`: a regular file
// ending in PNG's IEND chunk, synced. Otherwise removes it and throws
// std::runtime_error naming `target` and the reason ("No space left on
// device" when the filesystem is full, else what is wrong with the file).
void CheckWrittenPng(const std::filesystem::path& written, const std::filesystem::path& target);

// Writes `text` to `path` (temp + rename); std::runtime_error naming the
// path and the reason when the write fails.
void WriteText(const std::filesystem::path& path, const std::string& text);

}  // namespace hush
