//! Missions read a page at a time, oldest first, so that an export of the whole history
//! (`GET /api/missions.csv`) streams with one page in memory rather than every row.
//!
//! [`paging_statements!`] writes the backend method; the statement is the same on both
//! backends (the list filters of [`super::shared`], `seq` as the position).

/// `do_missions_after` for `impl $backend` (see the module docs).
macro_rules! paging_statements {
    ($backend:ty) => {
        impl $backend {
            async fn do_missions_after(
                &self,
                filter: &MissionFilter,
                after: Option<i64>,
                limit: usize,
            ) -> Result<$crate::store::MissionsAfter, StoreError> {
                let sql = concat!(
                    "SELECT ",
                    $crate::store::rows::mission_columns!(),
                    " FROM missions WHERE ",
                    $crate::store::shared::mission_filter!(),
                    " AND (CAST($6 AS BIGINT) IS NULL OR seq > $6) ORDER BY seq LIMIT $7"
                );
                let found = Self::bind_filter(sqlx::query(sql), filter)
                    .bind(after)
                    .bind(i64::try_from(limit).unwrap_or(i64::MAX))
                    .fetch_all(&self.pool)
                    .await?;
                let last = match found.last() {
                    Some(row) => Some($crate::store::rows::StoredRow::int(row, "seq")?),
                    None => after,
                };
                let missions = found
                    .iter()
                    .map($crate::store::rows::record)
                    .collect::<Result<Vec<_>, _>>()?;
                Ok((missions, last))
            }
        }
    };
}
pub(crate) use paging_statements;
