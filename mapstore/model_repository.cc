#include "mapstore/model_repository.h"

#include "common/errors.h"
#include "mapstore/database.h"

namespace cleanmap::mapstore {
namespace {

constexpr size_t kMaxModelBytes = 64 << 20;

ModelRecord ReadModelRow(const Statement& s, bool with_files) {
  ModelRecord r;
  r.kind = s.ColumnText(0);
  r.version = s.ColumnInt(1);
  r.created_at = s.ColumnDouble(2);
  r.metadata = s.ColumnText(3);
  r.active = s.ColumnInt(4) != 0;
  if (with_files) {
    r.model = std::string(s.ColumnBlob(5));
    r.range = std::string(s.ColumnBlob(6));
  }
  return r;
}

}  // namespace

void ValidateModel(const ModelRecord& record) {
  if (record.kind.empty() || record.kind.size() > 64) {
    throw InvalidInput("model kind must be 1..64 characters");
  }
  if (record.model.empty() || record.model.size() > kMaxModelBytes ||
      record.range.size() > kMaxModelBytes) {
    throw InvalidInput("a model needs 1 byte to 64 MiB of model data");
  }
}

int64_t ModelRepository::Add(const ModelRecord& record) {
  Statement next = db_.Prepare("SELECT coalesce(max(version), 0) + 1 FROM models WHERE kind = ?");
  next.Bind(1, record.kind);
  next.Step();
  const int64_t version = next.ColumnInt(0);
  db_.Prepare(
         "INSERT INTO models(kind, version, created_at, model, range, metadata) "
         "VALUES(?, ?, ?, ?, ?, ?)")
      .Bind(1, record.kind)
      .Bind(2, version)
      .Bind(3, record.created_at > 0 ? record.created_at : clock_.Now())
      .BindBlob(4, record.model)
      .BindBlob(5, record.range)
      .Bind(6, record.metadata.empty() ? std::string("{}") : record.metadata)
      .Run();
  return version;
}

void ModelRepository::Activate(const std::string& kind, int64_t version) {
  Statement exists = db_.Prepare("SELECT 1 FROM models WHERE kind = ? AND version = ?");
  exists.Bind(1, kind).Bind(2, version);
  if (!exists.Step()) {
    throw NotFound("no " + kind + " model version " + std::to_string(version), "model-not-found");
  }
  Deactivate(kind);
  db_.Prepare("UPDATE models SET active = 1 WHERE kind = ? AND version = ?")
      .Bind(1, kind)
      .Bind(2, version)
      .Run();
}

void ModelRepository::Deactivate(const std::string& kind) {
  db_.Prepare("UPDATE models SET active = 0 WHERE kind = ? AND active = 1").Bind(1, kind).Run();
}

std::optional<ModelRecord> ModelRepository::Find(const std::string& kind, int64_t version) {
  Statement s = db_.Prepare(
      "SELECT kind, version, created_at, metadata, active, model, range FROM models "
      "WHERE kind = ? AND version = ?");
  s.Bind(1, kind).Bind(2, version);
  if (!s.Step()) return std::nullopt;
  return ReadModelRow(s, true);
}

std::optional<ModelRecord> ModelRepository::Active(const std::string& kind) {
  Statement s = db_.Prepare(
      "SELECT kind, version, created_at, metadata, active, model, range FROM models "
      "WHERE kind = ? AND active = 1");
  s.Bind(1, kind);
  if (!s.Step()) return std::nullopt;
  return ReadModelRow(s, true);
}

std::vector<ModelRecord> ModelRepository::List(const std::string& kind) {
  Statement s = db_.Prepare(
      "SELECT kind, version, created_at, metadata, active FROM models WHERE kind = ? "
      "ORDER BY version DESC");
  s.Bind(1, kind);
  std::vector<ModelRecord> out;
  while (s.Step()) out.push_back(ReadModelRow(s, false));
  return out;
}

int ModelRepository::Prune(const std::string& kind, int keep) {
  db_.Prepare(
         "DELETE FROM models WHERE kind = ?1 AND active = 0 AND version NOT IN "
         "(SELECT version FROM models WHERE kind = ?1 ORDER BY version DESC LIMIT ?2)")
      .Bind(1, kind)
      .Bind(2, keep)
      .Run();
  return static_cast<int>(db_.Changes());
}

}  // namespace cleanmap::mapstore
