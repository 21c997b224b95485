#include "lightpaint/io/video.hpp"

#include <gtest/gtest.h>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libswscale/swscale.h>
}

#include <fstream>
#include <string>
#include <vector>

#include "lightpaint/core/error.hpp"
#include "test_files.hpp"

namespace lightpaint {
namespace {

namespace fs = std::filesystem;

// A black frame with a white 16 x 16 square whose left edge is at x = 8 * i.
Image square_frame(int w, int h, std::size_t i) {
  Image img;
  img.width = w;
  img.height = h;
  img.rgba.assign(static_cast<std::size_t>(w) * h * 4, 0);
  for (std::size_t p = 3; p < img.rgba.size(); p += 4) img.rgba[p] = 255;
  const int x0 = static_cast<int>(8 * i), y0 = 20;
  for (int y = y0; y < y0 + 16 && y < h; ++y)
    for (int x = x0; x < x0 + 16 && x < w; ++x)
      for (int c = 0; c < 3; ++c) img.rgba[(static_cast<std::size_t>(y) * w + x) * 4 + c] = 255;
  return img;
}

struct Decoded {
  std::string codec;
  int width = 0, height = 0;
  double fps = 0;
  std::vector<std::vector<std::uint8_t>> grey;  ///< each frame's luma, full range, width x height
};

// The file decoded with FFmpeg's own demuxer and decoder, as a player reads it.
Decoded decode(const fs::path& path) {
  Decoded d;
  AVFormatContext* f = nullptr;
  if (avformat_open_input(&f, path.c_str(), nullptr, nullptr) < 0) return d;
  avformat_find_stream_info(f, nullptr);
  const int s = av_find_best_stream(f, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  const AVCodecParameters* par = f->streams[s]->codecpar;
  const AVCodec* codec = avcodec_find_decoder(par->codec_id);
  d.codec = codec->name;
  d.width = par->width;
  d.height = par->height;
  d.fps = av_q2d(f->streams[s]->avg_frame_rate);
  AVCodecContext* c = avcodec_alloc_context3(codec);
  avcodec_parameters_to_context(c, par);
  avcodec_open2(c, codec, nullptr);
  AVPacket* pkt = av_packet_alloc();
  AVFrame* frame = av_frame_alloc();
  SwsContext* sws = nullptr;
  auto drain = [&] {
    while (avcodec_receive_frame(c, frame) == 0) {
      sws = sws_getCachedContext(
          sws, frame->width, frame->height, static_cast<AVPixelFormat>(frame->format), frame->width,
          frame->height, AV_PIX_FMT_GRAY8, SWS_POINT, nullptr, nullptr, nullptr);
      std::vector<std::uint8_t> grey(static_cast<std::size_t>(frame->width) * frame->height);
      std::uint8_t* dst[1] = {grey.data()};
      const int stride[1] = {frame->width};
      sws_scale(sws, frame->data, frame->linesize, 0, frame->height, dst, stride);
      d.grey.push_back(std::move(grey));
    }
  };
  while (av_read_frame(f, pkt) >= 0) {
    if (pkt->stream_index == s) {
      avcodec_send_packet(c, pkt);
      drain();
    }
    av_packet_unref(pkt);
  }
  avcodec_send_packet(c, nullptr);
  drain();
  sws_freeContext(sws);
  av_frame_free(&frame);
  av_packet_free(&pkt);
  avcodec_free_context(&c);
  avformat_close_input(&f);
  return d;
}

// Every frame is in the file, in order, where it was drawn: the square's centre is white and the
// place it left is black, frame by frame.
void expect_squares(const Decoded& d, int w, std::size_t count) {
  ASSERT_EQ(d.grey.size(), count);
  for (std::size_t i = 0; i < count; ++i) {
    const auto& g = d.grey[i];
    const int cx = static_cast<int>(8 * i) + 8, cy = 28;
    EXPECT_GT(g[static_cast<std::size_t>(cy) * d.width + cx], 200) << "frame " << i;
    if (i > 2) {
      EXPECT_LT(g[static_cast<std::size_t>(cy) * d.width + cx - 20], 40) << "frame " << i;
    }
    EXPECT_LT(g[static_cast<std::size_t>(5) * d.width + w - 3], 40) << "frame " << i;
  }
}

TEST(Video, mp4_is_h264_that_plays_every_frame_in_place) {
  const auto dir = test::temp_dir("video-mp4");
  VideoOptions o;
  o.width = 160;
  o.height = 64;
  o.fps = 60;
  std::size_t reported = 0;
  const std::string note = write_video(
      dir / "sweep.mp4", o, 12, [&](std::size_t i) { return square_frame(160, 64, i); },
      [&](std::size_t done) { reported = done; });
  EXPECT_EQ(reported, 12u);
  EXPECT_EQ(note, "");
  const Decoded d = decode(dir / "sweep.mp4");
  EXPECT_EQ(d.codec, "h264");
  EXPECT_EQ(d.width, 160);
  EXPECT_EQ(d.height, 64);
  EXPECT_NEAR(d.fps, 60, 1e-6);
  expect_squares(d, 160, 12);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), {}), 1);  // no temporary left
}

TEST(Video, without_an_h264_encoder_it_falls_back_to_mpeg4_and_says_why) {
  const auto dir = test::temp_dir("video-fallback");
  VideoOptions o;
  o.width = 160;
  o.height = 64;
  o.h264_encoder = "no-such-h264-encoder";  // as on an FFmpeg built without libx264
  const std::string note = write_video(dir / "sweep.mp4", o, 12,
                                       [&](std::size_t i) { return square_frame(160, 64, i); });
  EXPECT_NE(note.find("no-such-h264-encoder"), std::string::npos) << note;
  EXPECT_NE(note.find("MPEG-4 Part 2"), std::string::npos) << note;
  const Decoded d = decode(dir / "sweep.mp4");
  EXPECT_EQ(d.codec, "mpeg4");
  EXPECT_EQ(d.width, 160);
  expect_squares(d, 160, 12);
}

TEST(Video, avi_is_motion_jpeg_and_an_odd_size_is_padded) {
  const auto dir = test::temp_dir("video-avi");
  VideoOptions o;
  o.width = 161;
  o.height = 63;
  o.fps = 30;
  write_video(dir / "sweep.AVI", o, 10, [&](std::size_t i) { return square_frame(161, 63, i); });
  const Decoded d = decode(dir / "sweep.AVI");
  EXPECT_EQ(d.codec, "mjpeg");
  EXPECT_EQ(d.width, 162);
  EXPECT_EQ(d.height, 64);
  expect_squares(d, 161, 10);
  for (const auto& g : d.grey) EXPECT_LT(g[static_cast<std::size_t>(63) * 162 + 161], 40);
}

TEST(Video, bad_requests_are_refused_and_leave_no_file) {
  const auto dir = test::temp_dir("video-bad");
  VideoOptions o;
  o.width = 64;
  o.height = 32;
  auto frame = [&](std::size_t i) { return square_frame(64, 32, i); };
  EXPECT_THROW(write_video(dir / "sweep.gif", o, 3, frame), InputError);
  EXPECT_THROW(write_video(dir / "sweep.mp4", o, 0, frame), InputError);
  VideoOptions huge = o;
  huge.width = 100000;
  EXPECT_THROW(write_video(dir / "sweep.mp4", huge, 3, frame), InputError);
  VideoOptions slow = o;
  slow.fps = 0;
  EXPECT_THROW(write_video(dir / "sweep.mp4", slow, 3, frame), InputError);
  // A frame of another size, after two good ones: refused, and the half-written video removed.
  EXPECT_THROW(write_video(dir / "sweep.mp4", o, 3,
                           [&](std::size_t i) { return square_frame(i < 2 ? 64 : 32, 32, i); }),
               InputError);
  EXPECT_THROW(write_video("/nonexistent-folder/sweep.mp4", o, 3, frame), InputError);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), {}), 0);
  EXPECT_TRUE(is_video_file("a/b.MKV"));
  EXPECT_FALSE(is_video_file("a/b.png"));
}

}  // namespace
}  // namespace lightpaint
