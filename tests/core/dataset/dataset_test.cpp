// The capture layer on small generated files in a temp folder: each reader's frames, and each
// failure's message naming the file (unreadable, mismatched sizes, missing mask, empty folder).
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <thread>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "core/cloud/cloud_file.h"
#include "core/cloud/pcd_io.h"
#include "core/dataset/async_reader.h"
#include "core/dataset/cloud_captures.h"
#include "core/dataset/formats.h"
#include "core/dataset/image_sets.h"
#include "core/dataset/streams.h"
#include "core/dataset/workspace_capture.h"
#include "core/util/error.h"

namespace fs = std::filesystem;
using namespace furrow::dataset;

namespace {

fs::path fresh_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("furrow-dataset-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A w x h image whose pixel (0,0) is `value` in every channel: tells frames apart after decoding.
void write_image(const fs::path& p, int w, int h, int value) {
  fs::create_directories(p.parent_path());
  cv::Mat m(h, w, CV_8UC3, cv::Scalar(40, 80, 120));
  m.at<cv::Vec3b>(0, 0) = cv::Vec3b(static_cast<uchar>(value), static_cast<uchar>(value), static_cast<uchar>(value));
  ASSERT_TRUE(cv::imwrite(p.string(), m)) << p;
}

void write_mask(const fs::path& p, int w, int h, int white_columns) {
  fs::create_directories(p.parent_path());
  cv::Mat m(h, w, CV_8UC1, cv::Scalar(0));
  m.colRange(0, white_columns).setTo(255);
  ASSERT_TRUE(cv::imwrite(p.string(), m)) << p;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const furrow::Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(DatasetFormats, OneCaseInsensitiveImageListIncludingPgmAndPpm) {
  for (const char* name : {"a.png", "a.JPG", "a.jpeg", "a.Bmp", "a.tif", "a.TIFF", "a.pgm", "a.PPM"})
    EXPECT_TRUE(is_image_file(name)) << name;
  for (const char* name : {"a.pcd", "a.txt", "a", "a.mp4", "png"}) EXPECT_FALSE(is_image_file(name)) << name;
  EXPECT_TRUE(is_cloud_file("scan.PCD"));
  EXPECT_TRUE(is_cloud_file("scan.ply"));
  EXPECT_TRUE(is_cloud_file("scan.bin"));
  EXPECT_TRUE(is_video_file("run.MKV"));
}

TEST(DatasetFormats, ListImagesSortsAndSkipsOtherFiles) {
  const fs::path d = fresh_dir("list");
  write_mask(d / "b.pgm", 4, 3, 1);  // PGM is grey only
  write_image(d / "a.PNG", 4, 3, 2);
  std::ofstream(d / "notes.txt") << "x";
  const auto files = list_images(d);
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[0].filename(), "a.PNG");
  EXPECT_EQ(files[1].filename(), "b.pgm");
}

TEST(DatasetFormats, EmptyFolderAndMissingFolderNameTheFolder) {
  const fs::path d = fresh_dir("empty");
  const std::string empty = message_of([&] { list_images(d); });
  EXPECT_NE(empty.find("no images"), std::string::npos) << empty;
  EXPECT_NE(empty.find(d.string()), std::string::npos) << empty;
  const std::string missing = message_of([&] { list_images(d / "nope"); });
  EXPECT_NE(missing.find("not a folder: " + (d / "nope").string()), std::string::npos) << missing;
}

TEST(ImageSet, ReadsFramesInNameOrderAsBgr) {
  const fs::path d = fresh_dir("set");
  write_image(d / "000.png", 8, 6, 10);
  write_image(d / "001.ppm", 8, 6, 20);
  ImageSet set = ImageSet::from_folder(d);
  ASSERT_EQ(set.size(), std::optional<std::int64_t>(2));
  const Frame f = set.read(1);
  EXPECT_EQ(f.name, "001");
  EXPECT_EQ(f.index, 1);
  EXPECT_EQ(f.image.type(), CV_8UC3);
  EXPECT_EQ(f.image.at<cv::Vec3b>(0, 0)[0], 20);
  EXPECT_TRUE(std::isnan(f.timestamp_s));
  EXPECT_TRUE(f.truth.empty());
  EXPECT_NE(message_of([&] { set.read(2); }).find("frame 2 is out of range"), std::string::npos);
}

TEST(ImageSet, UnreadableFileIsNamed) {
  const fs::path d = fresh_dir("unreadable");
  write_image(d / "000.png", 8, 6, 10);
  std::ofstream(d / "001.png") << "not a png";
  ImageSet set = ImageSet::from_folder(d);
  const std::string m = message_of([&] { set.read(1); });
  EXPECT_NE(m.find("cannot read image '" + (d / "001.png").string() + "'"), std::string::npos) << m;
}

TEST(ImageSet, SameSizeRefusesAnOddFrameNamingBoth) {
  const fs::path d = fresh_dir("sizes");
  write_image(d / "000.png", 8, 6, 10);
  write_image(d / "001.png", 10, 6, 10);
  ImageSetOptions o;
  o.same_size = true;
  ImageSet strict = ImageSet::from_folder(d, o);
  const std::string m = message_of([&] { strict.read(1); });
  EXPECT_NE(m.find("'001.png' is 10x6 but image '000.png' is 8x6"), std::string::npos) << m;
  ImageSet loose = ImageSet::from_folder(d);
  EXPECT_EQ(loose.read(1).image.cols, 10);
}

TEST(StereoPairs, ReadsBothImagesAndRefusesUnequalSizes) {
  const fs::path d = fresh_dir("stereo");
  write_image(d / "left0.png", 8, 6, 1);
  write_image(d / "right0.png", 8, 6, 2);
  write_image(d / "left1.png", 8, 6, 3);
  write_image(d / "right1.png", 8, 4, 4);
  StereoPairs pairs({d / "left0.png", d / "left1.png"}, {d / "right0.png", d / "right1.png"}, d.string());
  const Frame f = pairs.read(0);
  EXPECT_EQ(f.image.at<cv::Vec3b>(0, 0)[0], 1);
  EXPECT_EQ(f.right.at<cv::Vec3b>(0, 0)[0], 2);
  EXPECT_EQ(f.right_source, d / "right0.png");
  const std::string m = message_of([&] { pairs.read(1); });
  EXPECT_NE(m.find("left image 'left1.png' is 8x6 but right image 'right1.png' is 8x4"), std::string::npos) << m;
  const std::string counts = message_of([&] { StereoPairs({d / "left0.png"}, {}, "here"); });
  EXPECT_NE(counts.find("1 left images but 0 right images"), std::string::npos) << counts;
}

TEST(ImageMaskSet, MatchesMasksByStemAndAppliesThePositiveValue) {
  const fs::path d = fresh_dir("masks");
  write_image(d / "images/007.jpg", 8, 6, 1);
  write_image(d / "images/008.jpg", 8, 6, 2);
  write_mask(d / "masks/008.png", 8, 6, 3);
  write_mask(d / "masks/007.png", 8, 6, 5);
  ImageMaskSet set = ImageMaskSet::from_folders(d / "images", d / "masks");
  ASSERT_EQ(set.masks_found(), 2u);
  const Frame f = set.read(1);
  EXPECT_EQ(f.name, "008");
  ASSERT_FALSE(f.truth.empty());
  EXPECT_EQ(cv::countNonZero(f.truth), 3 * 6);
  MaskSetOptions inverted;
  inverted.positive = 0;
  ImageMaskSet inv = ImageMaskSet::from_folders(d / "images", d / "masks", inverted);
  EXPECT_EQ(cv::countNonZero(inv.read(0).truth), 3 * 6);  // 8 - 5 black columns
}

TEST(ImageMaskSet, MissingMaskAndOddSizedMaskAreNamed) {
  const fs::path d = fresh_dir("masks-bad");
  write_image(d / "images/001.png", 8, 6, 1);
  write_image(d / "images/002.png", 8, 6, 1);
  write_mask(d / "masks/001.png", 4, 6, 2);
  const std::string missing = message_of([&] { ImageMaskSet::from_folders(d / "images", d / "masks"); });
  EXPECT_NE(missing.find("no mask for image 002.png in " + (d / "masks").string()), std::string::npos) << missing;
  MaskSetOptions optional;
  optional.require_masks = false;
  ImageMaskSet set = ImageMaskSet::from_folders(d / "images", d / "masks", optional);
  EXPECT_EQ(set.masks_found(), 1u);
  EXPECT_TRUE(set.read(1).truth.empty());
  const std::string odd = message_of([&] { set.read(0); });
  EXPECT_NE(odd.find("mask '001.png' is 4x6 but its image '001.png' is 8x6"), std::string::npos) << odd;
}

TEST(CloudCaptures, CloudFramesAndImageCloudPairsReadThroughTheCloudReader) {
  const fs::path d = fresh_dir("clouds");
  furrow::cloud::PointCloud c;
  c.points.resize(3);
  c.points[2].x = 4.5f;
  furrow::cloud::write_pcd(d / "clouds/000.pcd", c);
  write_image(d / "images/000.png", 8, 6, 9);
  CloudFrames frames = CloudFrames::from_folder(d / "clouds");
  const Frame f = frames.read(0);
  ASSERT_TRUE(f.cloud.has_value());
  ASSERT_EQ(f.cloud->size(), 3u);
  EXPECT_FLOAT_EQ(f.cloud->points[2].x, 4.5f);
  ImageCloudPairs pairs = ImageCloudPairs::from_folders(d / "images", d / "clouds");
  const Frame p = pairs.read(0);
  EXPECT_EQ(p.image.at<cv::Vec3b>(0, 0)[0], 9);
  EXPECT_EQ(p.cloud->size(), 3u);
  write_image(d / "images/001.png", 8, 6, 9);
  const std::string m = message_of([&] { ImageCloudPairs::from_folders(d / "images", d / "clouds"); });
  EXPECT_NE(m.find("no point cloud for image 001.png"), std::string::npos) << m;
  // PLY and KITTI .bin frames through the same reader.
  furrow::cloud::write_cloud(d / "more/a.ply", c);
  furrow::cloud::write_cloud(d / "more/b.bin", c);
  CloudFrames more = CloudFrames::from_folder(d / "more");
  ASSERT_EQ(more.size(), std::optional<std::int64_t>(2));
  EXPECT_FLOAT_EQ(more.read(0).cloud->points[2].x, 4.5f);
  EXPECT_FLOAT_EQ(more.read(1).cloud->points[2].x, 4.5f);
  const std::string empty = message_of([&] { CloudFrames::from_folder(d / "images"); });
  EXPECT_NE(empty.find("no point clouds"), std::string::npos) << empty;
}

TEST(Streams, MissingVideoAndMissingCameraSayWhatIsWrong) {
  const fs::path d = fresh_dir("streams");
  const std::string video = message_of([&] { VideoFile v(d / "run.mp4"); });
  EXPECT_NE(video.find("cannot read video '" + (d / "run.mp4").string() + "'"), std::string::npos) << video;
  std::ofstream(d / "junk.avi") << "not a video";
  const std::string junk = message_of([&] { VideoFile v(d / "junk.avi"); });
  EXPECT_NE(junk.find("junk.avi"), std::string::npos) << junk;
  const std::string cam = message_of([] { Camera c(97); });
  EXPECT_NE(cam.find("/dev/video97 does not exist"), std::string::npos) << cam;
}

TEST(Streams, VideoFramesComeInOrderWithTimestamps) {
  const fs::path d = fresh_dir("video");
  const fs::path file = d / "run.avi";
  {
    cv::VideoWriter w(file.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10.0, cv::Size(32, 24));
    if (!w.isOpened()) GTEST_SKIP() << "this OpenCV build cannot write MJPG AVI";
    for (int i = 0; i < 4; ++i) w.write(cv::Mat(24, 32, CV_8UC3, cv::Scalar(i * 60, i * 60, i * 60)));
  }
  VideoFile v(file);
  ASSERT_EQ(v.size(), std::optional<std::int64_t>(4));
  EXPECT_DOUBLE_EQ(v.fps(), 10.0);
  const Frame f2 = v.read(2);
  EXPECT_NEAR(f2.image.at<cv::Vec3b>(12, 16)[0], 120, 8);  // MJPG is lossy
  EXPECT_DOUBLE_EQ(f2.timestamp_s, 0.2);
  EXPECT_NEAR(v.read(0).image.at<cv::Vec3b>(12, 16)[0], 0, 8);  // a seek back
  EXPECT_NE(message_of([&] { v.read(4); }).find("out of range"), std::string::npos);
}

TEST(WorkspaceCapture, ImageSetWithMasksBesideItOpensAsImagesWithTruth) {
  const fs::path d = fresh_dir("ws");
  write_image(d / "farm/images/000.png", 8, 6, 1);
  write_image(d / "farm/images/001.png", 8, 6, 2);
  write_mask(d / "farm/masks/001.png", 8, 6, 2);
  furrow::io::Workspace w = furrow::io::Workspace::create(d);
  furrow::io::Dataset ds;
  ds.name = "farm";
  ds.files = {"farm/images/000.png", "farm/images/001.png"};
  w.add_dataset(ds);
  ASSERT_TRUE(is_segmentation_dataset(w, w.datasets[0]));
  const CaptureSpec spec = capture_spec(w, w.datasets[0]);
  EXPECT_EQ(spec.kind, CaptureSpec::Kind::Images);
  EXPECT_EQ(spec.masks_found, 1u);
  auto capture = open_capture(spec);
  EXPECT_EQ(capture->kind(), CaptureKind::ImagesWithMasks);
  EXPECT_TRUE(capture->read(0).truth.empty());
  EXPECT_EQ(cv::countNonZero(capture->read(1).truth), 12);
}

TEST(WorkspaceCapture, ImageSetWithACloudsFolderOpensAsImageCloudPairs) {
  const fs::path d = fresh_dir("ws-clouds");
  write_image(d / "rig/images/000.png", 8, 6, 3);
  write_image(d / "rig/images/001.png", 8, 6, 4);
  furrow::cloud::PointCloud c;
  c.points.resize(2);
  furrow::cloud::write_pcd(d / "rig/clouds/000.pcd", c);
  furrow::io::Workspace w = furrow::io::Workspace::create(d);
  furrow::io::Dataset ds;
  ds.name = "rig";
  ds.files = {"rig/images/000.png", "rig/images/001.png"};
  ds.meta = {{"clouds", "rig/clouds"}};
  w.add_dataset(ds);
  const CaptureSpec spec = capture_spec(w, w.datasets[0]);
  ASSERT_EQ(spec.kind, CaptureSpec::Kind::ImageCloudPairs);
  auto capture = open_capture(spec);
  const Frame f = capture->read(0);
  EXPECT_EQ(f.image.at<cv::Vec3b>(0, 0)[0], 3);
  ASSERT_TRUE(f.cloud.has_value());
  EXPECT_EQ(f.cloud->size(), 2u);
  const std::string m = message_of([&] { capture->read(1); });
  EXPECT_NE(m.find("001.pcd"), std::string::npos) << m;
}

TEST(AsyncReader, DeliversTheRequestedFrameOrTheError) {
  const fs::path d = fresh_dir("async");
  write_image(d / "000.png", 8, 6, 5);
  write_image(d / "001.png", 8, 6, 6);
  std::ofstream(d / "002.png") << "broken";
  CaptureSpec spec;
  spec.kind = CaptureSpec::Kind::Images;
  spec.images = list_images(d);
  AsyncReader reader;
  reader.open(spec);
  EXPECT_EQ(reader.frame_count(), 3);
  reader.request(1);
  auto f = reader.wait(5000);
  ASSERT_TRUE(f.has_value());
  EXPECT_TRUE(f->error.empty()) << f->error;
  EXPECT_EQ(f->image.at<cv::Vec3b>(0, 0)[0], 6);
  reader.request(2);
  f = reader.wait(5000);
  ASSERT_TRUE(f.has_value());
  EXPECT_NE(f->error.find("002.png"), std::string::npos) << f->error;
  reader.open(camera_spec(98));  // a new source drops what was read ahead
  reader.request(0);
  f = reader.wait(5000);
  ASSERT_TRUE(f.has_value());
  EXPECT_NE(f->error.find("/dev/video98"), std::string::npos) << f->error;
  EXPECT_NE(reader.status().find("/dev/video98"), std::string::npos);
}

TEST(AsyncReader, ReadsTheNextFrameAheadForPlayback) {
  const fs::path d = fresh_dir("prefetch");
  for (int i = 0; i < 3; ++i) write_image(d / ("00" + std::to_string(i) + ".png"), 8, 6, 10 + i);
  CaptureSpec spec;
  spec.kind = CaptureSpec::Kind::Images;
  spec.images = list_images(d);
  AsyncReader reader;
  reader.open(spec);
  reader.request(0);
  ASSERT_TRUE(reader.wait(5000).has_value());
  for (int k = 0; k < 500 && reader.prefetched_index() != 1; ++k) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_EQ(reader.prefetched_index(), 1);
  fs::remove(d / "001.png");  // frame 1 now comes only from the read-ahead
  reader.request(1);
  auto f = reader.wait(5000);
  ASSERT_TRUE(f.has_value());
  EXPECT_TRUE(f->error.empty()) << f->error;
  EXPECT_EQ(f->index, 1);
  EXPECT_EQ(f->image.at<cv::Vec3b>(0, 0)[0], 11);
  reader.request(0);  // a jump back reads again
  f = reader.wait(5000);
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->image.at<cv::Vec3b>(0, 0)[0], 10);
}

}  // namespace
