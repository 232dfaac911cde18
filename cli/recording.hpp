// A recording of a run's DDS traffic in SQLite (docs/record-replay.md), in the layout of
// rosbag2's sqlite3 storage: a `topics` table (id, name, type, serialization_format,
// offered_qos_profiles) and a `messages` table (id, topic_id, timestamp: reception time in
// ns, data: the serialized CDR payload), plus two tables of wadc's own: `wadc_samples`
// (each message's writer GUID and source time stamp) and `wadc_metadata` (key, value: the
// format, the scenario's text, the case's fingerprint).
#pragma once

#include <SQLiteCpp/SQLiteCpp.h>

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "comm/raw_samples.hpp"

namespace wadc::cli {

// The value of wadc_metadata's "format" that marks a wadc recording.
inline constexpr const char* kRecordingFormat = "wadc-record/1";

struct RecordedTopic {
  int id = 0;
  std::string name;
  std::string type;  // the wire type's name, "wadc::msg::PmuFrame"
};

struct RecordedMessage {
  int topic_id = 0;
  comm::RawSample sample;
};

// Writes a new recording at `path` (replacing a file there), committing every so many
// messages so that a recorder that is killed leaves a recording of what it had.
class RecordingWriter {
 public:
  explicit RecordingWriter(const std::string& path);
  ~RecordingWriter();
  void SetMetadata(const std::string& key, const std::string& value);
  // The id of a new topic; `qos_profile` names the XML profile its reader took.
  int AddTopic(const std::string& name, const std::string& type, const std::string& qos_profile);
  void Add(int topic_id, const comm::RawSample& sample);
  void Commit();
  long messages() const { return messages_; }

 private:
  void Begin();

  SQLite::Database db_;
  std::unique_ptr<SQLite::Transaction> transaction_;
  SQLite::Statement insert_message_;
  SQLite::Statement insert_sample_;
  long messages_ = 0;
  long uncommitted_ = 0;
};

// An existing recording, checked when opened: throws InputError naming the file and what
// was expected when it is no SQLite database, is damaged (a truncated file), lacks a table
// of the layout or the wadc format mark, or names a type that is no wadc wire type.
class Recording {
 public:
  explicit Recording(const std::string& path);
  const std::string& path() const { return path_; }
  const std::vector<RecordedTopic>& topics() const { return topics_; }
  // The topic `id` (one of topics()).
  const RecordedTopic& topic(int id) const;
  // The metadata's `key`, empty when there is none.
  std::string Metadata(const std::string& key) const;
  // Every message in the order it was received (messages.id).
  void ForEachMessage(const std::function<void(const RecordedMessage&)>& use) const;

 private:
  void RequireLayout() const;
  std::string path_;
  std::unique_ptr<SQLite::Database> db_;
  std::vector<RecordedTopic> topics_;
  std::map<std::string, std::string> metadata_;
};

}  // namespace wadc::cli
