// The file formats captures are read from, in one place: which extensions count as images,
// videos and point clouds (case-insensitive), listing a folder's images, and the one message
// per read failure that every reader, command and panel shows.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace furrow::dataset {

// Lower-case, with the dot: ".png". These are the lists; everything else asks them.
const std::vector<std::string>& image_extensions();  // .png .jpg .jpeg .bmp .tif .tiff .pgm .ppm
const std::vector<std::string>& video_extensions();  // .mp4 .avi .mkv .mov .webm
std::vector<std::string> cloud_extensions();         // .pcd .ply .bin: core/cloud's list (cloud::cloud_extensions)

// Every extension a capture can be read from (images, videos, clouds): what a file picker offers.
std::vector<std::string> capture_extensions();

std::string lower_extension(const std::filesystem::path& p);
bool is_image_file(const std::filesystem::path& p);
bool is_video_file(const std::filesystem::path& p);
bool is_cloud_file(const std::filesystem::path& p);
// "png, jpg, jpeg, ..." for messages.
std::string image_extensions_text();
std::string cloud_extensions_text();

// Image files of `dir`, sorted by name. Throws furrow::Error when `dir` is no folder or has no image.
std::vector<std::filesystem::path> list_images(const std::filesystem::path& dir);
// Point-cloud files of `dir`, sorted by name. Throws like list_images.
std::vector<std::filesystem::path> list_clouds(const std::filesystem::path& dir);

// The messages, so that one failure reads the same wherever it happens.
std::string unreadable_message(const std::string& what, const std::filesystem::path& file);  // what: "image", "mask", ...
std::string size_mismatch_message(const std::string& what, const std::filesystem::path& file, cv::Size size,
                                  const std::string& other_what, const std::filesystem::path& other, cv::Size other_size);
std::string missing_mask_message(const std::filesystem::path& image, const std::filesystem::path& masks_dir);
std::string empty_folder_message(const std::string& what, const std::filesystem::path& dir);  // what: "images", "point clouds"

// Decodes an image file as 8-bit BGR (grey files are expanded). Throws unreadable_message.
cv::Mat read_image_bgr(const std::filesystem::path& file);
// Decodes an image file as 8-bit grey (masks, board detection). Throws unreadable_message(what).
cv::Mat read_image_gray(const std::filesystem::path& file, const std::string& what = "image");
// Decodes an image file as stored (8- or 16-bit, any channels): ground-truth disparity and depth
// maps. Throws unreadable_message.
cv::Mat read_image_unchanged(const std::filesystem::path& file, const std::string& what);

}  // namespace furrow::dataset
