#include "cli/recording.hpp"

#include <algorithm>
#include <filesystem>

#include "core/error.hpp"

namespace wadc::cli {
namespace {

constexpr const char* kSchema = R"sql(
CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL,
                    serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL);
CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL,
                      timestamp INTEGER NOT NULL, data BLOB NOT NULL);
CREATE INDEX timestamp_idx ON messages (timestamp ASC);
CREATE TABLE wadc_samples(message_id INTEGER PRIMARY KEY, writer_guid TEXT NOT NULL,
                          source_timestamp INTEGER NOT NULL);
CREATE TABLE wadc_metadata(key TEXT PRIMARY KEY, value TEXT NOT NULL);
)sql";

// Messages per transaction: a recorder killed loses at most these.
constexpr long kCommitEvery = 2000;

SQLite::Database CreateDatabase(const std::string& path) {
  std::filesystem::remove(path);
  try {
    SQLite::Database db(path, SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
    db.exec(kSchema);
    return db;
  } catch (const SQLite::Exception& e) {
    throw InputError(path + ": cannot create the recording: " + e.what());
  }
}

const char* const kExpected = "expected a wadc recording (`wadc record`, docs/record-replay.md)";

}  // namespace

RecordingWriter::RecordingWriter(const std::string& path)
    : db_(CreateDatabase(path)),
      insert_message_(db_, "INSERT INTO messages(topic_id, timestamp, data) VALUES(?, ?, ?)"),
      insert_sample_(db_,
                     "INSERT INTO wadc_samples(message_id, writer_guid, source_timestamp) "
                     "VALUES(?, ?, ?)") {
  SetMetadata("format", kRecordingFormat);
  Begin();
}

RecordingWriter::~RecordingWriter() {
  try {
    Commit();
  } catch (const SQLite::Exception&) {  // nothing to do at the end: the earlier commits hold
  }
}

void RecordingWriter::Begin() { transaction_ = std::make_unique<SQLite::Transaction>(db_); }

void RecordingWriter::Commit() {
  if (!transaction_) return;
  transaction_->commit();
  transaction_.reset();
  uncommitted_ = 0;
  Begin();
}

void RecordingWriter::SetMetadata(const std::string& key, const std::string& value) {
  SQLite::Statement s(db_, "INSERT OR REPLACE INTO wadc_metadata(key, value) VALUES(?, ?)");
  s.bind(1, key);
  s.bind(2, value);
  s.exec();
}

int RecordingWriter::AddTopic(const std::string& name, const std::string& type,
                              const std::string& qos_profile) {
  SQLite::Statement s(db_,
                      "INSERT INTO topics(name, type, serialization_format, "
                      "offered_qos_profiles) VALUES(?, ?, 'cdr', ?)");
  s.bind(1, name);
  s.bind(2, type);
  s.bind(3, "fastdds_xml_profile: " + qos_profile);
  s.exec();
  return static_cast<int>(db_.getLastInsertRowid());
}

void RecordingWriter::Add(int topic_id, const comm::RawSample& sample) {
  insert_message_.bind(1, topic_id);
  insert_message_.bind(2, static_cast<std::int64_t>(sample.reception_time_ns));
  insert_message_.bind(3, sample.cdr.data(), static_cast<int>(sample.cdr.size()));
  insert_message_.exec();
  insert_message_.reset();
  insert_sample_.bind(1, static_cast<std::int64_t>(db_.getLastInsertRowid()));
  insert_sample_.bind(2, sample.writer_guid);
  insert_sample_.bind(3, static_cast<std::int64_t>(sample.source_time_ns));
  insert_sample_.exec();
  insert_sample_.reset();
  ++messages_;
  if (++uncommitted_ >= kCommitEvery) Commit();
}

Recording::Recording(const std::string& path) : path_(path) {
  if (!std::filesystem::is_regular_file(path))
    throw InputError(path + ": no such file; " + kExpected);
  try {
    db_ = std::make_unique<SQLite::Database>(path, SQLite::OPEN_READONLY);
    const std::string check = db_->execAndGet("PRAGMA quick_check").getString();
    if (check != "ok")
      throw InputError(path + ": a damaged SQLite file (" + check + "); " + kExpected);
    RequireLayout();
    SQLite::Statement meta(*db_, "SELECT key, value FROM wadc_metadata");
    while (meta.executeStep())
      metadata_[meta.getColumn(0).getString()] = meta.getColumn(1).getString();
    if (Metadata("format") != kRecordingFormat) {
      throw InputError(path + ": wadc_metadata.format is '" + Metadata("format") + "', expected '" +
                       kRecordingFormat + "'; " + kExpected);
    }
    SQLite::Statement topics(*db_, "SELECT id, name, type FROM topics ORDER BY id");
    while (topics.executeStep()) {
      RecordedTopic& t = topics_.emplace_back();
      t.id = topics.getColumn(0).getInt();
      t.name = topics.getColumn(1).getString();
      t.type = topics.getColumn(2).getString();
      const auto& known = comm::WireTypeNames();
      if (std::find(known.begin(), known.end(), t.type) == known.end()) {
        throw InputError(path + ": topic '" + t.name + "' has type '" + t.type +
                         "', which is no wadc wire type (idl/wadc.idl); expected a wadc recording");
      }
    }
  } catch (const SQLite::Exception& e) {
    throw InputError(path + ": " + e.what() + "; " + kExpected);
  }
}

void Recording::RequireLayout() const {
  for (const char* table : {"topics", "messages", "wadc_samples", "wadc_metadata"}) {
    SQLite::Statement s(*db_, "SELECT count(*) FROM sqlite_master WHERE type='table' AND name=?");
    s.bind(1, table);
    s.executeStep();
    if (s.getColumn(0).getInt() == 0) {
      throw InputError(path_ + ": no table '" + table + "'; " + kExpected);
    }
  }
}

const RecordedTopic& Recording::topic(int id) const {
  for (const RecordedTopic& t : topics_) {
    if (t.id == id) return t;
  }
  throw InputError(path_ + ": a message of topic id " + std::to_string(id) +
                   ", which the topics table lacks; " + kExpected);
}

std::string Recording::Metadata(const std::string& key) const {
  const auto found = metadata_.find(key);
  return found == metadata_.end() ? "" : found->second;
}

void Recording::ForEachMessage(const std::function<void(const RecordedMessage&)>& use) const {
  try {
    SQLite::Statement s(*db_,
                        "SELECT m.topic_id, m.timestamp, m.data, w.writer_guid, "
                        "w.source_timestamp FROM messages m LEFT JOIN wadc_samples w "
                        "ON w.message_id = m.id ORDER BY m.id");
    RecordedMessage m;
    while (s.executeStep()) {
      m.topic_id = s.getColumn(0).getInt();
      m.sample.reception_time_ns = s.getColumn(1).getInt64();
      const SQLite::Column data = s.getColumn(2);
      const auto* bytes = static_cast<const unsigned char*>(data.getBlob());
      m.sample.cdr.assign(bytes, bytes + data.getBytes());
      m.sample.writer_guid = s.getColumn(3).getString();
      m.sample.source_time_ns = s.getColumn(4).getInt64();
      use(m);
    }
  } catch (const SQLite::Exception& e) {
    throw InputError(path_ + ": reading its messages: " + e.what() + "; " + kExpected);
  }
}

}  // namespace wadc::cli
