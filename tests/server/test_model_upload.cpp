// POST /api/models (a robot from the dashboard): a good upload is served at once, with its zipped mesh, and again
// after a restart; a bad model gets every problem `nnm validate` lists, at once; zip entries or mesh paths that would
// land outside the model's folder, oversized bodies and oversized zips are refused, and nothing is left behind; a mesh
// zip of several MB fits its route's own body limit.
#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <nlohmann/json.hpp>

#include "engine/model/robot.hpp"
#include "server/api/errors_json.hpp"
#include "server/app/zip_extract.hpp"
#include "tests/server/support/clients.hpp"
#include "tests/server/support/server_process.hpp"
// minizip last: it defines DEF_MEM_LEVEL, a name Boost.Beast's zlib (in the clients) declares.
#include <zip.h>

namespace nnm::test {
namespace {

namespace fs = std::filesystem;

constexpr const char* kUrdf = R"(<?xml version="1.0"?>
<robot name="tiny">
  <link name="base"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 0.5"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="2"/></joint>
  <link name="l1"><inertial><origin xyz="0 0 -0.2"/><mass value="1"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.001"/></inertial>
    <visual><geometry><box size="0.05 0.05 0.4"/></geometry></visual></link>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0 -0.4"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="2"/></joint>
  <link name="l2"><inertial><origin xyz="0 0 -0.15"/><mass value="0.5"/>
    <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.0005"/></inertial>
    <visual><geometry><mesh filename="MESH"/></geometry></visual></link>
</robot>
)";

constexpr const char* kObj = "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0 0 -0.3\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n";

std::string urdf_with_mesh(const std::string& mesh_uri) {
  std::string urdf = kUrdf;
  return urdf.replace(urdf.find("MESH"), 4, mesh_uri);
}

// Written here (not the server's decoder run backwards), so that a slip in either shows.
std::string base64(const std::string& bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string text;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t block = 0;
    for (std::size_t k = 0; k < 3; ++k)
      block = (block << 8) | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    for (std::size_t k = 0; k < 4; ++k) text += k <= n ? kAlphabet[(block >> (18 - 6 * k)) & 0x3F] : '=';
  }
  return text;
}

std::string read_bytes(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(file), {});
}

// A zip of (entry name, content) pairs, deflated, built with minizip.
std::string make_zip(const fs::path& path, const std::vector<std::pair<std::string, std::string>>& entries) {
  zipFile zip = zipOpen64(path.c_str(), APPEND_STATUS_CREATE);
  EXPECT_NE(zip, nullptr);
  for (const auto& [name, content] : entries) {
    EXPECT_EQ(zipOpenNewFileInZip(zip, name.c_str(), nullptr, nullptr, 0, nullptr, 0, nullptr, Z_DEFLATED, 9), ZIP_OK);
    EXPECT_EQ(zipWriteInFileInZip(zip, content.data(), static_cast<unsigned>(content.size())), ZIP_OK);
    EXPECT_EQ(zipCloseFileInZip(zip), ZIP_OK);
  }
  EXPECT_EQ(zipClose(zip, nullptr), ZIP_OK);
  return read_bytes(path);
}

nlohmann::json tiny_model() {
  return {{"name", "Tiny arm"},
          {"joints", {"j1", "j2"}},
          {"gravity", {0, 0, -9.81}},
          {"elastic", {{"default", {{"type", "linear"}, {"k", {200, 100}}}}}},
          {"presets", {{{"name", "bent"}, {"q_eq_deg", {10, 20}}}}}};
}

nlohmann::json upload_body(const std::string& id, const std::string& urdf, const nlohmann::json& model) {
  return {{"id", id}, {"urdf", {{"name", "tiny.urdf"}, {"text", urdf}}}, {"model", model}};
}

// Every file below the directory, relative to it.
std::vector<std::string> files_below(const fs::path& dir) {
  std::vector<std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    if (entry.is_regular_file()) files.push_back(fs::relative(entry.path(), dir).generic_string());
  std::sort(files.begin(), files.end());
  return files;
}

class ModelUpload : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch_dir("model_upload");
    fs::create_directories(dir_ / "models");  // no built-in models: only what is uploaded
  }
  std::vector<std::string> args() const { return {"--models", (dir_ / "models").string()}; }
  fs::path data() const { return dir_ / "data"; }
  // An upload of model "slip" whose zip holds one OBJ entry of that name.
  HttpAnswer post_zip_entry(HttpClient& http, const std::string& entry) const {
    nlohmann::json body = upload_body("slip", urdf_with_mesh("evil.obj"), tiny_model());
    body["meshes_zip"] = base64(make_zip(dir_ / "slip.zip", {{entry, kObj}}));
    fs::remove(dir_ / "slip.zip");
    return http.post("/api/models", body);
  }

  fs::path dir_;
};

TEST_F(ModelUpload, AGoodUploadIsServedWithItsMeshAtOnceAndAfterARestart) {
  const std::string zip = make_zip(dir_ / "meshes.zip", {{"tiny/meshes/", ""}, {"tiny/meshes/link.obj", kObj}});
  nlohmann::json body = upload_body("tiny_arm", urdf_with_mesh("package://tiny/meshes/link.obj"), tiny_model());
  body["meshes_zip"] = base64(zip);
  nlohmann::json served;
  {
    ServerProcess server(data(), args());
    HttpClient http(server.port());
    const HttpAnswer answer = http.post("/api/models", body);
    ASSERT_EQ(answer.status, 201) << answer.body;
    EXPECT_EQ(answer.header("location"), "/api/models/tiny_arm");
    served = http.get("/api/models/tiny_arm").json();
    EXPECT_EQ(answer.json(), served);
    EXPECT_EQ(served["name"], "Tiny arm");
    std::string mesh_url;
    for (const nlohmann::json& visual : served["visuals"])
      if (visual["shape"] == "mesh") mesh_url = visual["mesh_url"].get<std::string>();
    ASSERT_FALSE(mesh_url.empty()) << served.dump();
    const HttpAnswer glb = http.get(mesh_url);
    ASSERT_EQ(glb.status, 200);
    EXPECT_EQ(glb.body.substr(0, 4), "glTF");
    const HttpAnswer modes = http.post("/api/linear_modes", {{"model", "tiny_arm"}, {"preset", "bent"}});
    EXPECT_EQ(modes.status, 200) << modes.body;
    // The same id again is refused; the first stays.
    EXPECT_EQ(http.post("/api/models", body).status, 409);
  }
  EXPECT_EQ(files_below(data() / "models"),
            (std::vector<std::string>{"tiny_arm/tiny.urdf", "tiny_arm/tiny/meshes/link.obj", "tiny_arm/tiny_arm.json"}));
  ServerProcess server(data(), args());
  HttpClient http(server.port());
  const nlohmann::json listed = http.get("/api/models").json()["models"];
  ASSERT_EQ(listed.size(), 1u);
  EXPECT_EQ(listed[0]["id"], "tiny_arm");
  EXPECT_EQ(http.get("/api/models/tiny_arm").json(), served);
}

TEST_F(ModelUpload, ABadModelGetsEveryProblemAsNnmValidateListsThem) {
  nlohmann::json model = tiny_model();
  model["joints"] = {"j1", "no_such_joint"};
  model["elastic"]["default"]["k"] = -5;
  model["presets"][0]["q_eq_deg"] = {10};
  ServerProcess server(data(), args());
  HttpClient http(server.port());
  const HttpAnswer answer = http.post("/api/models", upload_body("bad", urdf_with_mesh("tiny.obj"), model));
  ASSERT_EQ(answer.status, 422) << answer.body;
  const nlohmann::json json = answer.json();
  EXPECT_EQ(json["error"]["code"], "invalid_model");
  // The same files checked as `nnm validate` checks them (it prints each InputError's what()).
  const fs::path local = dir_ / "local";
  fs::create_directories(local);
  std::ofstream(local / "tiny.urdf") << urdf_with_mesh("tiny.obj");
  nlohmann::json file = model;
  file["urdf"] = "tiny.urdf";
  std::ofstream(local / "bad.json") << file.dump();
  const ModelCheck check = check_model_file(local / "bad.json");
  ASSERT_GE(check.errors.size(), 2u);
  ASSERT_EQ(json["problems"].size(), check.errors.size()) << json.dump(1);
  for (std::size_t i = 0; i < check.errors.size(); ++i) {
    EXPECT_EQ(json["problems"][i]["message"], check.errors[i].what());
    EXPECT_EQ(json["problems"][i]["field"], check.errors[i].field());
  }
  EXPECT_EQ(json["error"]["field"], check.errors.front().field());
  // A URDF that is no XML at all, and a xacro file.
  const HttpAnswer not_xml = http.post("/api/models", upload_body("bad", "<robot", tiny_model()));
  ASSERT_EQ(not_xml.status, 422) << not_xml.body;
  EXPECT_EQ(not_xml.json()["problems"][0]["field"], "urdf");
  nlohmann::json xacro = upload_body("bad", kUrdf, tiny_model());
  xacro["urdf"]["name"] = "tiny.urdf.xacro";
  const HttpAnswer xacro_answer = http.post("/api/models", xacro);
  ASSERT_EQ(xacro_answer.status, 422);
  EXPECT_NE(xacro_answer.json()["error"]["message"].get<std::string>().find("xacro"), std::string::npos);
  EXPECT_EQ(http.get("/api/models/bad").status, 404);
  EXPECT_TRUE(!fs::exists(data() / "models") || files_below(data() / "models").empty());
}

TEST_F(ModelUpload, NothingLandsOutsideTheModelsFolder) {
  ServerProcess server(data(), args());
  HttpClient http(server.port());
  for (const char* entry : {"../evil.obj", "/tmp/nnm_evil.obj", "tiny/../../evil.obj", "a\\..\\..\\evil.obj"}) {
    const HttpAnswer answer = post_zip_entry(http, entry);
    ASSERT_EQ(answer.status, 422) << entry << ": " << answer.body;
    EXPECT_EQ(answer.json()["error"]["code"], "unsafe_path") << entry;
    EXPECT_EQ(answer.json()["error"]["field"], "meshes_zip");
  }
  // A zip entry may not replace the model's own files.
  nlohmann::json replacing = upload_body("slip", urdf_with_mesh("evil.obj"), tiny_model());
  replacing["meshes_zip"] = base64(make_zip(dir_ / "slip.zip", {{"slip.json", "{}"}}));
  EXPECT_EQ(http.post("/api/models", replacing).status, 422);
  // Meshes the URDF names outside the folder (found by package:// search up the parents, or absolute) are refused.
  const fs::path outside = data() / "outside" / "meshes";
  fs::create_directories(outside);
  std::ofstream(outside / "link.obj") << kObj;
  for (const std::string& uri : {std::string("package://outside/meshes/link.obj"), (outside / "link.obj").string()}) {
    const HttpAnswer answer = http.post("/api/models", upload_body("slip", urdf_with_mesh(uri), tiny_model()));
    ASSERT_EQ(answer.status, 422) << uri << ": " << answer.body;
    EXPECT_EQ(answer.json()["problems"][0]["field"], "urdf") << uri;
  }
  EXPECT_EQ(http.get("/api/models/slip").status, 404);
  EXPECT_FALSE(fs::exists(dir_ / "evil.obj"));
  EXPECT_FALSE(fs::exists(data() / "evil.obj"));
  EXPECT_FALSE(fs::exists("/tmp/nnm_evil.obj"));
  EXPECT_TRUE(files_below(data() / "models").empty());
}

TEST_F(ModelUpload, AFiveMebibyteMeshZipLandsWhole) {
  // Real mesh sets are several MB (a texture beside each mesh): 5 MiB that do not deflate, over the 1 MiB of other routes.
  std::mt19937 random(13);
  std::string texture(5 << 20, '\0');
  for (char& byte : texture) byte = static_cast<char>(random());
  const std::string zip = make_zip(dir_ / "meshes.zip", {{"tiny/meshes/link.obj", kObj}, {"tiny/meshes/link.png", texture}});
  ASSERT_GT(zip.size(), std::size_t{5} << 20);
  nlohmann::json body = upload_body("big_meshes", urdf_with_mesh("package://tiny/meshes/link.obj"), tiny_model());
  body["meshes_zip"] = base64(zip);
  ServerProcess server(data(), args());
  HttpClient http(server.port());
  const HttpAnswer answer = http.post("/api/models", body);
  ASSERT_EQ(answer.status, 201) << answer.body.substr(0, 500);
  const fs::path folder = data() / "models" / "big_meshes";
  EXPECT_EQ(read_bytes(folder / "tiny/meshes/link.png"), texture);
  EXPECT_EQ(read_bytes(folder / "tiny/meshes/link.obj"), kObj);
}

TEST_F(ModelUpload, TooLargeIs413NamingTheLimitOrTheField) {
  ServerProcess server(data(), args());
  HttpClient http(server.port());
  // Over the route's own 48 MiB: refused from its Content-Length, before the body is read.
  nlohmann::json body = upload_body("big", urdf_with_mesh("tiny.obj"), tiny_model());
  body["meshes_zip"] = std::string((48 << 20) + 1, 'A');
  const HttpAnswer over = http.post("/api/models", body);
  ASSERT_EQ(over.status, 413) << over.body;
  EXPECT_NE(over.json()["error"]["message"].get<std::string>().find(std::to_string(48 << 20) + " bytes"), std::string::npos) << over.body;
  // Within the body limit, a URDF over its own 4 MiB: the field is named.
  const HttpAnswer urdf = http.post("/api/models", upload_body("big", std::string((4 << 20) + 1, ' '), tiny_model()));
  ASSERT_EQ(urdf.status, 413) << urdf.body;
  EXPECT_EQ(urdf.json()["error"]["field"], "urdf.text");
  // The other routes keep 1 MiB.
  const HttpAnswer other = http.post("/api/linear_modes", {{"model", std::string(2 << 20, 'x')}});
  ASSERT_EQ(other.status, 413) << other.body;
  EXPECT_NE(other.json()["error"]["message"].get<std::string>().find(std::to_string(1 << 20) + " bytes"), std::string::npos) << other.body;
  EXPECT_EQ(http.get("/api/models/big").status, 404);
  EXPECT_TRUE(!fs::exists(data() / "models") || files_below(data() / "models").empty());
}

TEST_F(ModelUpload, TheBodyLimitIsAServeOption) {
  std::vector<std::string> options = args();
  options.insert(options.end(), {"--max-upload", "2"});
  ServerProcess server(data(), options);
  HttpClient http(server.port());
  nlohmann::json body = upload_body("big", urdf_with_mesh("tiny.obj"), tiny_model());
  body["meshes_zip"] = std::string(3 << 20, 'A');
  const HttpAnswer answer = http.post("/api/models", body);
  ASSERT_EQ(answer.status, 413) << answer.body;
  EXPECT_NE(answer.json()["error"]["message"].get<std::string>().find(std::to_string(2 << 20) + " bytes"), std::string::npos) << answer.body;
}

TEST_F(ModelUpload, AnEntryPathProblemIs422NamingTheEntry) {
  ServerProcess server(data(), args());
  HttpClient http(server.port());
  // Below the model's own files (they were 500: the URDF could not be written over the zip's folder), and a segment
  // longer than the file system takes (255 bytes on Linux).
  const std::string long_segment(300, 'a');
  for (const std::string& entry : {std::string("tiny.urdf/link.obj"), std::string("slip.json/"), long_segment + "/link.obj",
                                   "meshes/" + long_segment + ".obj"}) {
    const HttpAnswer answer = post_zip_entry(http, entry);
    ASSERT_EQ(answer.status, 422) << entry << ": " << answer.body;
    EXPECT_EQ(answer.json()["error"]["field"], "meshes_zip") << entry;
    EXPECT_NE(answer.json()["error"]["message"].get<std::string>().find("'" + entry + "'"), std::string::npos) << answer.body;
  }
  EXPECT_EQ(http.get("/api/models/slip").status, 404);
  EXPECT_TRUE(files_below(data() / "models").empty());
}

TEST_F(ModelUpload, UnknownKeysAre400NamingTheirPath) {
  ServerProcess server(data(), args());
  HttpClient http(server.port());
  nlohmann::json body = upload_body("keys", urdf_with_mesh("tiny.obj"), tiny_model());
  body["mesh_zip"] = "";  // a slip of meshes_zip
  HttpAnswer answer = http.post("/api/models", body);
  ASSERT_EQ(answer.status, 400) << answer.body;
  EXPECT_EQ(answer.json()["error"]["code"], "unknown_field");
  EXPECT_EQ(answer.json()["error"]["field"], "mesh_zip");
  body.erase("mesh_zip");
  body["urdf"]["path"] = "/tmp/tiny.urdf";
  answer = http.post("/api/models", body);
  ASSERT_EQ(answer.status, 400) << answer.body;
  EXPECT_EQ(answer.json()["error"]["field"], "urdf.path");
  EXPECT_EQ(http.get("/api/models/keys").status, 404);
}

// The zip limits themselves, small (the server's are 4000 entries and 256 MiB unpacked): counted while inflating.
TEST(ZipExtract, LimitsOnEntriesAndUnpackedBytesAre413) {
  const fs::path dir = scratch_dir("zip_limits");
  make_zip(dir / "big.zip", {{"zeros.bin", std::string(100000, '\0')}});
  make_zip(dir / "many.zip", {{"a.obj", kObj}, {"b.obj", kObj}, {"c.obj", kObj}});
  const auto status_of = [&](const std::string& zip, app::ZipLimits limits) {
    const fs::path folder = dir / ("out_" + zip);
    fs::create_directories(folder);
    try {
      app::extract_zip(dir / zip, folder, limits, {}, "meshes_zip");
      return 200;
    } catch (const api::ApiException& e) {
      return e.error().status;
    }
  };
  EXPECT_EQ(status_of("big.zip", {.max_entries = 10, .max_unpacked_bytes = 50000}), 413);
  EXPECT_EQ(status_of("many.zip", {.max_entries = 2, .max_unpacked_bytes = 1000000}), 413);
  EXPECT_EQ(status_of("many.zip", {.max_entries = 3, .max_unpacked_bytes = 1000000}), 200);
  EXPECT_EQ(read_bytes(dir / "out_many.zip" / "c.obj"), kObj);
  std::ofstream(dir / "not.zip") << "no zip";
  EXPECT_EQ(status_of("not.zip", {}), 422);
}

}  // namespace
}  // namespace nnm::test
