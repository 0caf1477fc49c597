//! A finished mission's recording read back from the store: its record, scenario, events
//! and compressed frames, owned, written as MCAP ([`StoredMission::write_mcap`]) with its
//! frames decoded a chunk at a time, so that a long recording is never held decoded.

use std::io::{Seek, Write};

use sim_core::{Event, MissionOptions, Scenario};
use uuid::Uuid;

use crate::app::scenarios;
use crate::domain::model::MissionRecord;
use crate::http::error::AppError;
use crate::store::frames;
use crate::store::{FramesBlob, MissionStore};

use super::export::{ExportError, McapStream, RecordingHead};

/// Everything stored about one finished mission that its recording needs.
pub struct StoredMission {
    /// The mission row (status, spec, times, result).
    pub record: MissionRecord,
    /// The scenario it ran on.
    pub scenario: Scenario,
    /// Its options.
    pub options: MissionOptions,
    /// Recorded frames, as stored (compressed).
    pub frames: FramesBlob,
    /// Recorded events.
    pub events: Vec<Event>,
}

impl StoredMission {
    /// What the recording is about.
    pub fn head(&self) -> RecordingHead<'_> {
        RecordingHead {
            mission_id: Some(self.record.id),
            scenario: &self.scenario,
            options: &self.options,
            // A finished mission has started; `created_at` is the fallback for rows of
            // older versions that did not keep it.
            started_at_ms: self.record.started_at.unwrap_or(self.record.created_at),
        }
    }

    /// Frames recorded.
    pub fn frame_count(&self) -> u64 {
        u64::try_from(self.frames.frame_count).unwrap_or(0)
    }

    /// Write the recording as an MCAP file into `w`, decoding the stored frames a chunk
    /// at a time; returns `w`.
    pub fn write_mcap<W: Write + Seek>(&self, w: W) -> Result<W, ExportError> {
        let mut stream = McapStream::start(&self.head(), w)?;
        stream.push_events(&self.events);
        let mut failed = None;
        let decoded = frames::for_each_frames(&self.frames, |chunk| {
            stream.push_frames(&chunk).map_err(|e| {
                failed = Some(e);
                std::io::Error::other("writing MCAP")
            })
        });
        if let Some(e) = failed {
            return Err(e);
        }
        decoded.map_err(ExportError::Frames)?;
        stream.finish(self.record.result.as_deref())
    }
}

/// Load mission `id` for export: 404 when unknown or when it recorded nothing (failed, or
/// cancelled while queued), 409 while queued or running, 410 when the retention policy
/// pruned it (as `GET …/frames`).
pub async fn load(store: &dyn MissionStore, id: Uuid) -> Result<StoredMission, AppError> {
    let record = store
        .mission(id)
        .await?
        .ok_or_else(|| AppError::NotFound(format!("no mission {id}")))?;
    if !record.status.is_terminal() {
        return Err(AppError::Conflict {
            code: "not_finished",
            message: format!(
                "mission {id} is {}; its recording is written when it ends (watch it live instead)",
                record.status.api_name()
            ),
        });
    }
    let Some(blob) = store.frames(id).await? else {
        if let Some(pruned) = AppError::recording_pruned(&record) {
            return Err(pruned);
        }
        return Err(AppError::NotFound(format!(
            "mission {id} recorded no frames ({})",
            record.status.api_name()
        )));
    };
    let scenario = scenarios::of_mission(store, id, &record.spec.scenario, record.inline_scenario)
        .await?
        .ok_or_else(|| {
            AppError::NotFound(format!(
                "the scenario '{}' of mission {id} no longer exists",
                record.spec.scenario
            ))
        })?;
    let (blob, events) = tokio::task::spawn_blocking(move || {
        frames::decode_events(&blob).map(|events| (blob, events))
    })
    .await
    .map_err(|e| AppError::Internal(anyhow::anyhow!("decoding frames of {id}: {e}")))?
    .map_err(|e| AppError::Internal(anyhow::anyhow!("decoding frames of {id}: {e}")))?;
    let options = record
        .result
        .as_ref()
        .map(|r| r.options.clone())
        .unwrap_or_else(|| record.spec.options());
    Ok(StoredMission {
        record,
        scenario,
        options,
        frames: blob,
        events,
    })
}
