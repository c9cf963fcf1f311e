#include "render/internal/mp4_faststart.h"

extern "C" {
#include <libavformat/avformat.h>
}

#include <memory>

namespace hush::internal {
namespace {

struct InputCloser {
  void operator()(AVFormatContext* context) const { avformat_close_input(&context); }
};
struct OutputCloser {
  void operator()(AVFormatContext* context) const {
    if (context->pb != nullptr) avio_closep(&context->pb);
    avformat_free_context(context);
  }
};
struct PacketFreer {
  void operator()(AVPacket* packet) const { av_packet_free(&packet); }
};

using Input = std::unique_ptr<AVFormatContext, InputCloser>;
using Output = std::unique_ptr<AVFormatContext, OutputCloser>;

Input OpenInput(const std::filesystem::path& path) {
  AVFormatContext* context = nullptr;
  if (avformat_open_input(&context, path.c_str(), nullptr, nullptr) < 0) return nullptr;
  Input input(context);
  if (avformat_find_stream_info(context, nullptr) < 0) return nullptr;
  return input;
}

// An MP4 muxer at `path` with the streams of `input`, its header written
// with the index-first flag.
Output OpenOutput(const std::filesystem::path& path, const AVFormatContext& input) {
  AVFormatContext* context = nullptr;
  if (avformat_alloc_output_context2(&context, nullptr, "mp4", path.c_str()) < 0) return nullptr;
  Output output(context);
  for (unsigned k = 0; k < input.nb_streams; ++k) {
    AVStream* stream = avformat_new_stream(context, nullptr);
    if (stream == nullptr ||
        avcodec_parameters_copy(stream->codecpar, input.streams[k]->codecpar) < 0) {
      return nullptr;
    }
    stream->codecpar->codec_tag = 0;  // the muxer's own tag for the codec ('avc1')
    stream->time_base = input.streams[k]->time_base;
  }
  if (avio_open(&context->pb, path.c_str(), AVIO_FLAG_WRITE) < 0) return nullptr;
  AVDictionary* options = nullptr;
  av_dict_set(&options, "movflags", "+faststart", 0);
  const int header = avformat_write_header(context, &options);
  av_dict_free(&options);
  return header < 0 ? nullptr : std::move(output);
}

}  // namespace

std::string RemuxIndexFirst(const std::filesystem::path& input_path,
                            const std::filesystem::path& output_path) {
  const Input input = OpenInput(input_path);
  if (input == nullptr) return "cannot read " + input_path.string();
  const Output output = OpenOutput(output_path, *input);
  if (output == nullptr) return "cannot start " + output_path.string();
  const std::unique_ptr<AVPacket, PacketFreer> packet(av_packet_alloc());
  // Every packet, its times in the output stream's time base.
  while (av_read_frame(input.get(), packet.get()) >= 0) {
    const int k = packet->stream_index;
    av_packet_rescale_ts(packet.get(), input->streams[k]->time_base, output->streams[k]->time_base);
    packet->pos = -1;
    if (av_interleaved_write_frame(output.get(), packet.get()) < 0) {
      return "cannot write " + output_path.string();
    }
  }
  if (av_write_trailer(output.get()) < 0) return "cannot finish " + output_path.string();
  return "";
}

}  // namespace hush::internal
