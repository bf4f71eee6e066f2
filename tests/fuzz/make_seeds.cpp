// Writes the seed corpora of the fuzz targets below a folder, one
// subfolder per corpus (tests/fuzz/corpus/<corpus>/): small valid samples
// of each message as Fast DDS serializes them, disparity files written by
// WriteDisparity, and a few CSV and YAML texts (the config target also
// reads the shipped files in config/). Files named regression_* are not
// written here: they once crashed a target and stay as seeds so that the
// fix stays. Run it again after a message type changes and commit what it
// writes:
//
//   xhmap_fuzz_make_seeds tests/fuzz/corpus
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "DiagnosticArrayPubSubTypes.h"
#include "DisparityImagePubSubTypes.h"
#include "ImuPubSubTypes.h"
#include "ObstacleArrayPubSubTypes.h"
#include "OccupancyGridPubSubTypes.h"
#include "XHMapPubSubTypes.h"
#include "services/common/disparity_io/disparity_io.h"
#include "services/common/mcap/mcap_writer.h"

namespace {

namespace fs = std::filesystem;

fs::path root;

void WriteBytes(const std::string& corpus, const std::string& name, const std::string& bytes) {
  const fs::path dir = root / corpus;
  fs::create_directories(dir);
  std::ofstream out(dir / name, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + (dir / name).string());
}

// The payload a writer sends, encapsulation included.
template <typename PubSubType>
void WriteSample(const std::string& corpus, const std::string& name,
                 typename PubSubType::type message) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&message)());
  if (!type.serialize(&message, &payload)) throw std::runtime_error("cannot serialize " + name);
  WriteBytes(corpus, name,
             std::string(reinterpret_cast<const char*>(payload.data), payload.length));
}

template <typename Header>
void Stamp(Header& header, const std::string& frame_id) {
  header.stamp().sec(1700000000);
  header.stamp().nanosec(250000000);
  header.frame_id(frame_id);
}

// --- DisparityImage ----------------------------------------------------------

stereo_msgs::msg::dds_::DisparityImage_ Disparity(unsigned width, unsigned height,
                                                  const std::string& encoding,
                                                  unsigned padding_bytes) {
  stereo_msgs::msg::dds_::DisparityImage_ m;
  Stamp(m.header(), "stereo_left");
  auto& image = m.image();
  image.header(m.header());
  image.width(width);
  image.height(height);
  image.encoding(encoding);
  const unsigned pixel_bytes = encoding == "32FC1" ? 4 : 1;
  image.step(width * pixel_bytes + padding_bytes);
  image.data().assign(static_cast<std::size_t>(image.step()) * height, 0);
  for (unsigned v = 0; v < height; ++v) {
    for (unsigned u = 0; u < width; ++u) {
      std::uint8_t* p = image.data().data() + v * image.step() + u * pixel_bytes;
      const float d = 9.0f + static_cast<float>(v * 4 + (u % 3));
      if (pixel_bytes == 4) {
        std::memcpy(p, &d, sizeof d);
      } else {
        *p = static_cast<std::uint8_t>(d);
      }
    }
  }
  m.f(486.0f);
  m.t(0.12f);
  m.valid_window().width(width);
  m.valid_window().height(height);
  m.min_disparity(0.0f);
  m.max_disparity(64.0f);
  m.delta_d(1.0f / 16);
  return m;
}

void DisparitySeeds() {
  using Type = stereo_msgs::msg::dds_::DisparityImage_PubSubType;
  WriteSample<Type>("disparity_image", "float_8x6", Disparity(8, 6, "32FC1", 0));
  WriteSample<Type>("disparity_image", "mono8_8x6", Disparity(8, 6, "mono8", 0));
  WriteSample<Type>("disparity_image", "8uc1_5x3_padded", Disparity(5, 3, "8UC1", 3));
  WriteSample<Type>("disparity_image", "float_4x4_padded", Disparity(4, 4, "32FC1", 8));
  auto with_nan = Disparity(4, 2, "32FC1", 0);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(with_nan.image().data().data() + 4, &nan, sizeof nan);
  WriteSample<Type>("disparity_image", "float_4x2_nan", with_nan);
}

// --- Imu ---------------------------------------------------------------------

sensor_msgs::msg::dds_::Imu_ Imu(double roll_rad, double pitch_rad) {
  sensor_msgs::msg::dds_::Imu_ m;
  Stamp(m.header(), "imu_link");
  // Z-Y-X with yaw 0.
  const double cr = std::cos(roll_rad / 2), sr = std::sin(roll_rad / 2);
  const double cp = std::cos(pitch_rad / 2), sp = std::sin(pitch_rad / 2);
  m.orientation().w(cr * cp);
  m.orientation().x(sr * cp);
  m.orientation().y(cr * sp);
  m.orientation().z(-sr * sp);
  m.orientation_covariance()[0] = 1e-4;
  m.orientation_covariance()[4] = 1e-4;
  m.orientation_covariance()[8] = 1e6;
  m.angular_velocity_covariance()[0] = -1;
  m.linear_acceleration().z(9.80665);
  return m;
}

void ImuSeeds() {
  using Type = sensor_msgs::msg::dds_::Imu_PubSubType;
  WriteSample<Type>("imu", "level", Imu(0.0, 0.0));
  WriteSample<Type>("imu", "rolled_pitched", Imu(0.2, -0.1));
  auto zero = Imu(0.0, 0.0);
  zero.orientation().w(0.0);
  WriteSample<Type>("imu", "zero_quaternion", zero);
}

// --- OccupancyGrid -----------------------------------------------------------

nav_msgs::msg::dds_::OccupancyGrid_ Grid(unsigned width, unsigned height, float resolution_m) {
  nav_msgs::msg::dds_::OccupancyGrid_ m;
  Stamp(m.header(), "base_link");
  m.info().map_load_time(m.header().stamp());
  m.info().resolution(resolution_m);
  m.info().width(width);
  m.info().height(height);
  m.info().origin().position().x(0.2);
  m.info().origin().position().y(-0.5 * height * resolution_m);
  m.info().origin().orientation().w(1.0);
  m.data().resize(static_cast<std::size_t>(width) * height);
  for (std::size_t i = 0; i < m.data().size(); ++i) {
    const int value = i % 7 == 0 ? 100 : i % 5 == 0 ? -1 : i % 3 == 0 ? 40 : 0;
    m.data()[i] = static_cast<std::uint8_t>(static_cast<std::int8_t>(value));
  }
  return m;
}

void GridSeeds() {
  using Type = nav_msgs::msg::dds_::OccupancyGrid_PubSubType;
  WriteSample<Type>("occupancy_grid", "grid_12x9", Grid(12, 9, 0.5f));
  WriteSample<Type>("occupancy_grid", "grid_40x30", Grid(40, 30, 0.1f));
  WriteSample<Type>("occupancy_grid", "grid_1x1", Grid(1, 1, 1.0f));
  WriteSample<Type>("occupancy_grid", "grid_empty", Grid(0, 0, 0.1f));
}

// --- ObstacleArray -----------------------------------------------------------

xhmap_msgs::msg::dds_::ObstacleArray_ Tracks(int count) {
  xhmap_msgs::msg::dds_::ObstacleArray_ m;
  Stamp(m.header(), "base_link");
  for (int i = 0; i < count; ++i) {
    xhmap_msgs::msg::dds_::Obstacle_ o;
    o.id(static_cast<std::uint32_t>(i + 1));
    o.position().x(1.5 + i);
    o.position().y(0.4 * i - 0.5);
    o.position_covariance()[0] = 0.01;
    o.position_covariance()[4] = 0.02;
    o.position_covariance()[8] = -1;
    o.velocity().y(0.1 * i);
    o.velocity_covariance()[0] = 0.04;
    o.velocity_covariance()[8] = -1;
    o.size().x(0.3);
    o.size().y(0.5);
    o.detection_count(static_cast<std::uint32_t>(10 * (i + 1)));
    o.age(1.5 * i);
    m.obstacles().push_back(o);
  }
  return m;
}

void TrackSeeds() {
  using Type = xhmap_msgs::msg::dds_::ObstacleArray_PubSubType;
  WriteSample<Type>("obstacle_array", "none", Tracks(0));
  WriteSample<Type>("obstacle_array", "one", Tracks(1));
  WriteSample<Type>("obstacle_array", "three", Tracks(3));
}

// --- DiagnosticArray ---------------------------------------------------------

void DiagnosticSeeds() {
  using Type = diagnostic_msgs::msg::dds_::DiagnosticArray_PubSubType;
  diagnostic_msgs::msg::dds_::DiagnosticArray_ m;
  Stamp(m.header(), "");
  WriteSample<Type>("diagnostic_array", "no_status", m);
  diagnostic_msgs::msg::dds_::DiagnosticStatus_ s;
  s.level(0);
  s.name("xhmap-obstacles");
  s.message("running");
  s.hardware_id("stereo");
  for (const auto& [key, value] : std::vector<std::pair<std::string, std::string>>{
           {"tilt", "live"}, {"tilt_age_s", "0.02"}, {"bad_samples", "0"}, {"rate_hz", "30.0"}}) {
    diagnostic_msgs::msg::dds_::KeyValue_ kv;
    kv.key(key);
    kv.value(value);
    s.values().push_back(kv);
  }
  m.status().push_back(s);
  WriteSample<Type>("diagnostic_array", "one_status", m);
  s.level(1);
  s.name("xhmap-tilt");
  s.values().resize(1);
  m.status().push_back(s);
  WriteSample<Type>("diagnostic_array", "two_status", m);
}

// --- XHMap -------------------------------------------------------------------

void XhMapSeeds() {
  using Type = xhmap_msgs::msg::dds_::XHMap_PubSubType;
  xhmap_msgs::msg::dds_::XHMap_ m;
  Stamp(m.header(), "stereo_left");
  m.bands(4);
  m.bins(3);
  m.band_width(32);
  m.min_disparity(8.5f);
  m.max_disparity(11.5f);
  m.f(486.0f);
  m.t(0.12f);
  m.cx(63.5f);
  m.counts({0, 3, 40, 1, 0, 0, 7, 7, 7, 250, 0, 1});
  WriteSample<Type>("xhmap", "bands4_bins3", m);
  m.bands(20);
  m.bins(32);
  m.min_disparity(8.5f);
  m.max_disparity(40.5f);
  m.counts().assign(20 * 32, 0);
  m.counts()[5 * 32 + 10] = 120;
  WriteSample<Type>("xhmap", "bands20_bins32", m);
}

// --- Disparity files ---------------------------------------------------------

cv::Mat SmallDisparity() {
  cv::Mat d(3, 5, CV_32FC1);
  for (int r = 0; r < d.rows; ++r) {
    for (int c = 0; c < d.cols; ++c) d.at<float>(r, c) = c == 0 ? 0.0f : 9.5f + r * 3 + c;
  }
  return d;
}

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// The png corpus starts each file with the fuzz target's format byte.
void WriteRasterSeed(const std::string& name, char format_byte, xhmap::io::DisparityFormat format,
                     const std::string& extension) {
  const fs::path tmp = fs::temp_directory_path() / ("xhmap_seed" + extension);
  xhmap::io::WriteDisparity(tmp.string(), SmallDisparity(), format);
  WriteBytes("disparity_png", name, std::string(1, format_byte) + ReadFile(tmp));
  fs::remove(tmp);
}

void DisparityFileSeeds() {
  using xhmap::io::DisparityFormat;
  const fs::path tmp = fs::temp_directory_path() / "xhmap_seed.pfm";
  xhmap::io::WriteDisparity(tmp.string(), SmallDisparity(), DisparityFormat::kPfm);
  WriteBytes("disparity_pfm", "host_order_5x3", ReadFile(tmp));
  fs::remove(tmp);
  // The other byte order by hand: positive scale, big-endian floats.
  std::string big = "Pf\n2 1\n1.0\n";
  for (const float d : {12.25f, -1.0f}) {
    std::uint32_t bits = 0;
    std::memcpy(&bits, &d, sizeof d);
    for (int shift = 24; shift >= 0; shift -= 8) big.push_back(static_cast<char>(bits >> shift));
  }
  WriteBytes("disparity_pfm", "big_endian_2x1", big);

  WriteRasterSeed("auto_kitti_5x3", 0, DisparityFormat::kKitti16, ".png");
  WriteRasterSeed("plain8_5x3", 1, DisparityFormat::kPlain8, ".png");
  WriteRasterSeed("plain16_5x3", 2, DisparityFormat::kKitti16, ".png");
  WriteRasterSeed("kitti_5x3", 3, DisparityFormat::kKitti16, ".png");
  WriteRasterSeed("pgm_plain8_5x3", 1, DisparityFormat::kPlain8, ".pgm");
}

// --- Text readers ------------------------------------------------------------

void TextSeeds() {
  WriteBytes("tilt_csv", "angles",
             "# roll and pitch [rad]\nt,roll,pitch\n0.0,0.01,-0.02\n0.02,0.012,-0.019\n"
             "0.04,0.015,-0.018\n");
  WriteBytes("tilt_csv", "accel", "t,ax,ay,az\n0,0,0,9.81\n0.5,-0.3,0.2,9.7\n1.0,0.1,0.1,9.8\n");
  WriteBytes("tilt_csv", "one_row", "t, roll, pitch\n\n12.5, 0.0, 0.0\n");

  // First byte: model and sigma-point scheme of the fuzz target.
  WriteBytes("ukf_csv", "position_simon",
             std::string(1, '\0') + "t,d,u\n0,147.7,17.5\n0.1,146.9,18.0\n0.2,148.3,17.1\n");
  WriteBytes("ukf_csv", "velocity_julier",
             std::string(1, '\3') + "# moving\n0,40,320\n0.5,41,318\n1.0,42.5,315\n");
  WriteBytes("ukf_csv", "velocity_merwe",
             std::string(1, '\5') + " 0 , 12.0 , 100 \n1,12.2,101\n\n2,12.4,102\n");

  WriteBytes("config", "tilt_csv_source",
             "tilt:\n  rate_hz: 50\n  source: csv\n  csv:\n    path: log.csv\n    loop: true\n");
  WriteBytes("config", "dds_only", "dds:\n  transport: localhost\n  domain_id: 7\n");
  WriteBytes("config", "anchors",
             "base: &b {focal_px: 486, baseline_m: 0.12}\ncamera:\n  <<: *b\n  width: [1, 2]\n");
}

// --- MCAP recordings ---------------------------------------------------------

// Small recordings as xhmap-record writes them, one per chunk compression,
// plus one cut short the way a killed recorder leaves a file.
void McapSeeds() {
  namespace mcap = xhmap::mcap;
  for (const mcap::Compression c :
       {mcap::Compression::kNone, mcap::Compression::kLz4, mcap::Compression::kZstd}) {
    const fs::path dir = root / "mcap";
    fs::create_directories(dir);
    const std::string path = (dir / ("recording_" + mcap::CompressionName(c))).string();
    {
      mcap::McapWriterOptions options;
      options.compression = c;
      options.chunk_size = 200;
      mcap::McapWriter writer(path, options);
      const std::uint16_t schema = writer.AddSchema("sensor_msgs/msg/Imu", "ros2msg", "float64 x");
      const std::uint16_t channel = writer.AddChannel(schema, "/tilt/imu", "cdr", {{"k", "v"}});
      for (std::uint32_t i = 0; i < 6; ++i) {
        const std::vector<std::uint8_t> data(16 + 8 * i, static_cast<std::uint8_t>(i));
        writer.Write(channel, i, 1000 + i, 900 + i, data.data(), data.size());
      }
      writer.Close();
    }
    if (c == mcap::Compression::kNone) {
      std::ifstream in(path, std::ios::binary);
      std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
      WriteBytes("mcap", "recording_cut", bytes.substr(0, bytes.size() * 2 / 3));
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: xhmap_fuzz_make_seeds CORPUS_ROOT\n";
    return 2;
  }
  root = argv[1];
  try {
    DisparitySeeds();
    ImuSeeds();
    GridSeeds();
    TrackSeeds();
    DiagnosticSeeds();
    XhMapSeeds();
    DisparityFileSeeds();
    TextSeeds();
    McapSeeds();
  } catch (const std::exception& e) {
    std::cerr << "xhmap_fuzz_make_seeds: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
