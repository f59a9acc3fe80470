// decode_plan_request, decode_execute_request, png_size and the
// multipart/form-data parser on hand-made parts and bodies, and WorkQueue's admission with jobs that wait for the test (no
// clock in any assertion).
#include <future>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "serve/request.hpp"
#include "serve/work_queue.hpp"

namespace graspcell {
namespace {

/// The first 24 bytes of a PNG of `width` x `height`: signature, IHDR length, type, size.
std::string png_header(std::uint32_t width, std::uint32_t height) {
  std::string h("\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR", 16);
  for (std::uint32_t v : {width, height})
    for (int shift = 24; shift >= 0; shift -= 8) h.push_back(static_cast<char>((v >> shift) & 0xff));
  return h;
}

std::vector<FormPart> pair_parts(std::uint32_t width = 640, std::uint32_t height = 480) {
  return {{"left", "left.png", png_header(width, height)},
          {"right", "right.png", png_header(width, height)},
          {"camera", "cam.yaml", "%YAML:1.0\n"}};
}

/// The InputError's key, or "" if decoding succeeded.
std::string failing_field(const std::vector<FormPart>& parts, const RequestLimits& limits = {}) {
  try {
    decode_plan_request(parts, limits);
  } catch (const InputError& e) {
    return e.key();
  }
  return "";
}

TEST(PngSize, ReadsTheHeaderAndRejectsOtherBytes) {
  const PngSize s = png_size(png_header(640, 480), "left");
  EXPECT_EQ(s.width, 640);
  EXPECT_EQ(s.height, 480);
  EXPECT_THROW(png_size("GIF89a", "left"), InputError);
  EXPECT_THROW(png_size(png_header(0, 480), "left"), InputError);
  EXPECT_THROW(png_size(png_header(0x80000000u, 1), "left"), InputError);
}

TEST(DecodePlanRequest, TakesAWellFormedRequest) {
  std::vector<FormPart> parts = pair_parts();
  parts.push_back({"grippers", "", " a, b "});
  parts.push_back({"top_k", "", "12"});
  const PlanRequest r = decode_plan_request(parts, {});
  ASSERT_TRUE(r.pair.has_value());
  EXPECT_FALSE(r.cloud.has_value());
  EXPECT_EQ(r.pair->width, 640);
  EXPECT_EQ(r.pair->height, 480);
  EXPECT_EQ(r.pair->camera.name, "cam.yaml");
  EXPECT_EQ(r.grippers, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(r.top_k, 12);
  EXPECT_FALSE(r.weights.has_value());
}

TEST(DecodePlanRequest, TakesACloudInsteadOfAPair) {
  const PlanRequest ply = decode_plan_request({{"cloud", "scan.PLY", "ply\n"}}, {});
  ASSERT_TRUE(ply.cloud.has_value());
  EXPECT_FALSE(ply.pair.has_value());
  EXPECT_TRUE(ply.cloud_is_ply);
  EXPECT_EQ(ply.cloud->name, "scan.PLY");
  EXPECT_FALSE(decode_plan_request({{"cloud", "scan.pcd", "VERSION 0.7\n"}}, {}).cloud_is_ply);
  EXPECT_EQ(failing_field({{"cloud", "scan.xyz", "1 2 3\n"}}), "cloud");
  std::vector<FormPart> both = pair_parts();
  both.push_back({"cloud", "scan.ply", "ply\n"});
  EXPECT_EQ(failing_field(both), "left");
}

TEST(DecodePlanRequest, NamesTheFieldOfEachMistake) {
  std::vector<FormPart> parts = pair_parts();
  parts.erase(parts.begin() + 1);
  EXPECT_EQ(failing_field(parts), "right");
  parts = pair_parts();
  parts.push_back({"camera", "", "again"});
  EXPECT_EQ(failing_field(parts), "camera");
  parts = pair_parts();
  parts.push_back({"colour", "", "red"});
  EXPECT_EQ(failing_field(parts), "colour");
  parts = pair_parts(640, 480);
  parts[1].content = png_header(640, 479);
  EXPECT_EQ(failing_field(parts), "right");
  for (const char* bad : {"0", "-1", "1001", "3.5", "", "12345678901"}) {
    parts = pair_parts();
    parts.push_back({"top_k", "", bad});
    EXPECT_EQ(failing_field(parts), "top_k") << bad;
  }
  for (const char* bad : {"a,,b", "a,a", " "}) {
    parts = pair_parts();
    parts.push_back({"grippers", "", bad});
    EXPECT_EQ(failing_field(parts), "grippers") << bad;
  }
}

TEST(DecodePlanRequest, ImagesOverThePixelLimitAreTooLarge) {
  RequestLimits limits;
  limits.max_image_pixels = 640 * 480 - 1;
  EXPECT_THROW(decode_plan_request(pair_parts(), limits), RequestTooLarge);
  limits.max_image_pixels = 640 * 480;
  EXPECT_NO_THROW(decode_plan_request(pair_parts(), limits));
}

TEST(DecodeExecuteRequest, AnExperimentMakesTheSceneAnIdAndMustStayInItsFolder) {
  const auto parts = [](const std::string& experiment) {
    return std::vector<FormPart>{{"experiment", "", experiment}, {"scene", "", "gen-000001"},
                                 {"grasps", "g.csv", "px\n"}};
  };
  const ExecuteRequest r = decode_execute_request(parts("sub/smoke.yaml"), {});
  ASSERT_TRUE(r.experiment.has_value());
  EXPECT_EQ(r.experiment->experiment, "sub/smoke.yaml");
  EXPECT_EQ(r.experiment->scene, "gen-000001");
  EXPECT_TRUE(r.scene.content.empty());
  const std::vector<std::string> outside = {"../demo.yaml", "/etc/smoke.yaml", "a/../../x.yaml", "a//b.yaml",
                                            "./x.yaml",     "smoke.yml",       std::string("a\0b.yaml", 8)};
  for (const std::string& bad : outside) {
    try {
      decode_execute_request(parts(bad), {});
      ADD_FAILURE() << bad << " was taken";
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), "experiment") << bad;
    }
  }
}

TEST(FormDataBoundary, TakesQuotedAndPlainBoundariesOfFormDataOnly) {
  EXPECT_EQ(form_data_boundary("multipart/form-data; boundary=abc"), "abc");
  EXPECT_EQ(form_data_boundary("Multipart/Form-Data;boundary=\"a b;c\""), "a b;c");
  EXPECT_EQ(form_data_boundary("multipart/form-data; charset=utf-8; BOUNDARY=x"), "x");
  EXPECT_FALSE(form_data_boundary("multipart/mixed; boundary=abc"));
  EXPECT_FALSE(form_data_boundary("multipart/form-data"));
  EXPECT_FALSE(form_data_boundary("multipart/form-data; boundary="));
  EXPECT_FALSE(form_data_boundary("multipart/form-data; boundary=\"unterminated"));
  EXPECT_FALSE(form_data_boundary("multipart/form-data; boundary=" + std::string(71, 'b')));
  EXPECT_FALSE(form_data_boundary(""));
}

/// The InputError's message from parse_form_data, or "" if it parsed.
std::string form_data_error(const std::string& body) {
  try {
    parse_form_data(body, "XyZ");
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "body");
    return e.message();
  }
  return "";
}

TEST(ParseFormData, CutsPartsWithBinaryContentPreambleAndEpilogue) {
  // Content with CR, LF, NUL and the boundary's text not after CRLF "--".
  const std::string png = std::string("\x89PNG\r\n\x1a\n\0\0XyZ--XyZ\r\n-XyZ", 22);
  const std::string body = "preamble\r\n--XyZ\r\n"
                           "Content-Disposition: form-data; name=\"left\"; filename=\"l e\\\"ft.png\"\r\n"
                           "Content-Type: image/png\r\n\r\n" +
                           png +
                           "\r\n--XyZ  \r\n"
                           "content-disposition: FORM-DATA; name=top_k\r\n\r\n"
                           "5\r\n--XyZ\r\n"
                           "Content-Disposition: form-data; name=\"empty\"\r\n\r\n"
                           "\r\n--XyZ--\r\nepilogue --XyZ\r\n";
  const std::vector<FormPart> parts = parse_form_data(body, "XyZ");
  ASSERT_EQ(parts.size(), 3u);
  EXPECT_EQ(parts[0].name, "left");
  EXPECT_EQ(parts[0].filename, "l e\"ft.png");
  EXPECT_EQ(parts[0].content, png);
  EXPECT_EQ(parts[1].name, "top_k");
  EXPECT_EQ(parts[1].filename, "");
  EXPECT_EQ(parts[1].content, "5");
  EXPECT_EQ(parts[2].name, "empty");
  EXPECT_EQ(parts[2].content, "");
  // The first boundary may open the body; a body of no parts is one.
  EXPECT_EQ(parse_form_data("--XyZ\r\nContent-Disposition: form-data; name=a\r\n\r\nx\r\n--XyZ--", "XyZ").size(), 1u);
  EXPECT_TRUE(parse_form_data("--XyZ--\r\n", "XyZ").empty());
}

TEST(ParseFormData, NamesWhatIsWrongWithAMalformedBody) {
  const std::string part = "Content-Disposition: form-data; name=a\r\n\r\nx";
  EXPECT_NE(form_data_error("no boundary here").find("no boundary"), std::string::npos);
  EXPECT_NE(form_data_error("--XyZ\r\n" + part).find("no closing boundary"), std::string::npos);
  EXPECT_NE(form_data_error("--XyZ\r\n" + part + "\r\n--XyZ").find("CRLF"), std::string::npos);
  EXPECT_NE(form_data_error("--XyZ garbage\r\n" + part + "\r\n--XyZ--").find("CRLF"), std::string::npos);
  EXPECT_NE(form_data_error("--XyZ\r\nContent-Disposition: form-data; name=a").find("no end of its headers"),
            std::string::npos);
  EXPECT_NE(form_data_error("--XyZ\r\nno colon\r\n\r\nx\r\n--XyZ--").find("without ':'"), std::string::npos);
  EXPECT_NE(form_data_error("--XyZ\r\nContent-Type: text/plain\r\n\r\nx\r\n--XyZ--").find("no Content-Disposition"),
            std::string::npos);
  EXPECT_NE(form_data_error("--XyZ\r\nContent-Disposition: attachment; name=a\r\n\r\nx\r\n--XyZ--").find("form-data"),
            std::string::npos);
  EXPECT_NE(form_data_error("--XyZ\r\nContent-Disposition: form-data; filename=a\r\n\r\nx\r\n--XyZ--").find("name="),
            std::string::npos);
  std::string many;
  for (int i = 0; i < 3; ++i) many += "--XyZ\r\n" + part + "\r\n";
  many += "--XyZ--";
  EXPECT_EQ(parse_form_data(many, "XyZ", 3).size(), 3u);
  try {
    parse_form_data(many, "XyZ", 2);
    ADD_FAILURE() << "a third part was taken";
  } catch (const InputError& e) {
    EXPECT_NE(e.message().find("more than 2 parts"), std::string::npos);
  }
}

TEST(WorkQueue, AdmitsWorkersPlusQueueThenRefuses) {
  WorkQueue queue(1, 1);
  auto a = queue.admit();
  auto b = queue.admit();
  ASSERT_TRUE(a && b);
  EXPECT_FALSE(queue.admit());
  EXPECT_EQ(queue.stats().admitted, 2);
  a.reset();
  EXPECT_TRUE(queue.admit());  // a place freed is a place again
}

TEST(WorkQueue, RunsJobsAndDropsOnesPastTheirDeadlineBeforeTheyStart) {
  WorkQueue queue(1, 1);
  int ran = 0;
  EXPECT_TRUE(queue.run(queue.admit(), [&](Loop&) { ++ran; }, std::chrono::steady_clock::time_point::max()));
  EXPECT_EQ(ran, 1);
  // Job a holds the only worker until the test releases it.
  std::promise<void> started, release;
  std::shared_future<void> released = release.get_future().share();
  auto a = std::async(std::launch::async, [&] {
    return queue.run(
        queue.admit(),
        [&started, released](Loop&) {
          started.set_value();
          released.wait();
        },
        std::chrono::steady_clock::time_point::max());
  });
  started.get_future().wait();
  EXPECT_EQ(queue.stats().running, 1);
  // Job b's deadline passes while it waits: its caller is told so, and it never runs.
  bool b_ran = false;
  EXPECT_FALSE(queue.run(queue.admit(), [&](Loop&) { b_ran = true; }, std::chrono::steady_clock::now()));
  EXPECT_FALSE(queue.admit());  // b keeps its place until the worker drops it
  release.set_value();
  EXPECT_TRUE(a.get());
  for (int i = 0; i < 2000 && queue.stats().admitted > 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_EQ(queue.stats().admitted, 0);
  EXPECT_FALSE(b_ran);
}

}  // namespace
}  // namespace graspcell
