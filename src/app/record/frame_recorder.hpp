#pragma once
// Writing frames out: one PNG (upright RGB, stb_image_write), a numbered PNG sequence, or an MP4 through
// an ffmpeg pipe. Recorders write on their own thread from a short queue; the caller asks hasRoom()
// before taking the next simulated frame, so a slow disk slows the simulation, never drops a frame.
// Every file appears whole or not at all (written under a temporary name, then renamed), and the
// first failure (a full disk, an unwritable folder, ffmpeg exiting) stops the recording with a message.

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace sph::app {

/// Writes an RGB image (rows top to bottom) as PNG. Returns "" or the reason it failed.
[[nodiscard]] std::string writePng(const std::filesystem::path& file, int width, int height,
                                   const std::vector<std::uint8_t>& rgb);

/// "frame_00012.png"
[[nodiscard]] std::string frameFileName(int index);

/// Whether an `ffmpeg` executable is on PATH, and the one-line advice when it is not.
[[nodiscard]] bool ffmpegAvailable();
/// An executable called `name` in one of $PATH's folders.
[[nodiscard]] bool programOnPath(const std::string& name);
[[nodiscard]] std::string ffmpegMissingMessage();

class FrameRecorder {
public:
    /// A PNG sequence DIR/frame_00000.png, ... (DIR created). nullptr + `error` if DIR is not writable.
    [[nodiscard]] static std::unique_ptr<FrameRecorder> pngSequence(const std::filesystem::path& dir, int firstIndex,
                                                                    std::string& error);
    /// An H.264 MP4 (yuv420p, playable everywhere) of width x height frames at `fps`.
    [[nodiscard]] static std::unique_ptr<FrameRecorder> video(const std::filesystem::path& file, int width, int height,
                                                              double fps, std::string& error);
    ~FrameRecorder();
    FrameRecorder(const FrameRecorder&) = delete;
    FrameRecorder& operator=(const FrameRecorder&) = delete;

    /// Room in the queue for one more frame (false also once the recording has failed).
    [[nodiscard]] bool hasRoom() const;
    /// Queues the next frame (RGB, upright). Frames of a video must all have the size it was opened with.
    void push(std::vector<std::uint8_t> rgb, int width, int height);
    /// Writes what is queued and closes. Returns "" or the first failure's message.
    std::string finish();
    [[nodiscard]] bool failed() const;
    [[nodiscard]] std::string error() const;
    [[nodiscard]] int framesWritten() const;
    [[nodiscard]] const std::filesystem::path& target() const { return target_; }

private:
    struct Frame {
        std::vector<std::uint8_t> rgb;
        int width = 0, height = 0;
    };
    FrameRecorder() = default;
    void start();
    void run();
    std::string writeFrame(const Frame& f);

    std::filesystem::path target_;   // the folder (PNG) or the final MP4 file
    std::filesystem::path partial_;  // the MP4 while it is being written
    bool isVideo_ = false;
    int width_ = 0, height_ = 0;
    int nextIndex_ = 0;
    std::FILE* pipe_ = nullptr;

    mutable std::mutex mutex_;
    std::condition_variable cv_;
    std::deque<Frame> queue_;
    bool closing_ = false;
    bool finished_ = false;
    std::string error_;
    int written_ = 0;
    std::thread worker_;
};

}  // namespace sph::app
