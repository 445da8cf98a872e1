//! The in-memory columnar [`Table`] that every pipeline stage returns.
//!
//! A table is an ordered list of named columns of equal length. A column holds
//! one of five kinds of values ([`ColumnData`]):
//!
//! | variant            | arrow type            | polars dtype          | nulls |
//! |--------------------|-----------------------|-----------------------|-------|
//! | `F64(Vec<f64>)`    | `Float64`, not null   | `Float64`             | no    |
//! | `OptF64(Vec<Option<f64>>)` | `Float64`, nullable | `Float64`         | yes   |
//! | `I64(Vec<i64>)`    | `Int64`, not null     | `Int64`               | no    |
//! | `Bool(Vec<bool>)`  | `Boolean`, not null   | `Boolean`             | no    |
//! | `Str(Vec<String>)` | `Utf8`, not null      | `String`              | no    |
//!
//! `OptF64` exists for columns that are legitimately empty on some rows, such
//! as published reference values that only some configurations have.
//!
//! # Building
//!
//! Tables are built either column by column with [`Table::push`] (which returns
//! a `Result`), or with the chaining [`TableBuilder`] whose `with_*` methods
//! never fail and whose [`TableBuilder::build`] validates everything at once:
//!
//! ```
//! # use susplab::table::{Table, TableError};
//! # fn main() -> Result<(), TableError> {
//! let t = Table::builder()
//!     .with_str("controller", ["passive", "skyhook"])
//!     .with_i64("seed", vec![1, 2])
//!     .with_f64("rms_accel", vec![0.91, 0.42])
//!     .with_opt_f64("published", vec![Some(0.9), None])
//!     .build()?;
//! assert_eq!((t.num_rows(), t.num_columns()), (2, 4));
//! # Ok(())
//! # }
//! ```
//!
//! Validation rejects columns whose length differs from the first column and
//! duplicate column names ([`TableError`]). Nothing in this module panics on
//! bad input.
//!
//! # Conversions
//!
//! * [`Table::to_record_batch`] / [`Table::from_record_batch`] /
//!   [`Table::from_record_batches`] convert to and from arrow.
//! * [`Table::to_polars`] / [`Table::from_polars`] convert to and from polars.
//!
//! Values survive both round trips bit for bit (NaN payloads and `-0.0`
//! included). The only thing that can change is the *variant* of a float
//! column on the polars side: polars has no per-column "nullable" flag, so
//! [`Table::from_polars`] returns `OptF64` for a `Float64` column that
//! contains at least one null and `F64` otherwise. Arrow fields do carry the
//! flag, so the arrow round trip (and therefore the Parquet lake) preserves the
//! variant exactly: a nullable `Float64` field always comes back as `OptF64`.
//!
//! When converting *from* arrow or polars, narrower numeric types are widened
//! (`Float32` → `f64`; signed and unsigned integers up to 64 bits → `i64`,
//! failing if a `UInt64` value does not fit) and `LargeUtf8` / `Utf8View`
//! strings are accepted. Nulls in any column other than a float column are an
//! error, as is any other type.
//!
//! # Equality
//!
//! `PartialEq` for tables compares float values by their bit patterns, so a
//! NaN equals the same NaN and `0.0 != -0.0`. This is "same content"
//! equality, which is what round-trip tests and content addressing need.
//! [`Table::fingerprint`] is a blake3 hash of exactly that content.
//!
//! # Aggregation
//!
//! [`Table::group_stats`] computes per-group mean, sample standard deviation
//! and count with a polars lazy `group_by`; it is how Monte Carlo results are
//! summarised.

use std::fmt;
use std::sync::Arc;

use arrow::array::{Array, ArrayRef, AsArray, BooleanArray, Float64Array, Int64Array, StringArray};
use arrow::datatypes::{
    DataType as ArrowType, Field, Float32Type, Float64Type, Int8Type, Int16Type, Int32Type,
    Int64Type, Schema, SchemaRef, UInt8Type, UInt16Type, UInt32Type, UInt64Type,
};
use arrow::error::ArrowError;
use arrow::record_batch::{RecordBatch, RecordBatchOptions};
use polars::prelude as pl;
use polars::prelude::IntoLazy;

/// Errors from building, accessing or converting a [`Table`].
#[derive(Debug, thiserror::Error)]
pub enum TableError {
    /// A column's length differs from the table's row count.
    #[error(
        "column `{column}` has {found} rows but the table has {expected}; \
         all columns of a table must have the same length"
    )]
    LengthMismatch {
        column: String,
        expected: usize,
        found: usize,
    },
    /// Two columns share a name.
    #[error("column name `{0}` appears twice; column names in a table must be unique")]
    DuplicateColumn(String),
    /// A column was asked for by a name the table does not have.
    #[error("no column named `{name}`; the table has: {available}")]
    NoSuchColumn { name: String, available: String },
    /// A column exists but holds another kind of value than was asked for.
    #[error("column `{column}` holds {found} values, not {expected}")]
    TypeMismatch {
        column: String,
        expected: &'static str,
        found: ColumnType,
    },
    /// An arrow or polars column has a type a table cannot hold.
    #[error(
        "column `{column}` has type {dtype}, which a susplab table cannot hold \
         (supported: f64, f64 with nulls, i64, bool, UTF-8 string)"
    )]
    UnsupportedType { column: String, dtype: String },
    /// An arrow or polars column that is not a float column contains nulls.
    #[error(
        "column `{column}` ({kind}) contains {count} null(s); \
         only f64 columns may contain nulls"
    )]
    UnexpectedNulls {
        column: String,
        kind: &'static str,
        count: usize,
    },
    /// An integer did not fit into `i64`.
    #[error("column `{column}`: value {value} does not fit into i64")]
    IntegerOverflow { column: String, value: u64 },
    /// Two tables or batches that should share a schema do not.
    #[error("schema mismatch: {0}")]
    SchemaMismatch(String),
    /// An error reported by arrow.
    #[error("arrow: {0}")]
    Arrow(#[from] ArrowError),
    /// An error reported by polars.
    #[error("polars: {0}")]
    Polars(#[from] pl::PolarsError),
}

/// The kind of values a column holds (the variant of [`ColumnData`] without
/// the data).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ColumnType {
    F64,
    OptF64,
    I64,
    Bool,
    Str,
}

impl ColumnType {
    /// Short name used in messages and schema descriptions: `f64`, `f64?`
    /// (nullable), `i64`, `bool`, `str`.
    pub fn name(self) -> &'static str {
        match self {
            ColumnType::F64 => "f64",
            ColumnType::OptF64 => "f64?",
            ColumnType::I64 => "i64",
            ColumnType::Bool => "bool",
            ColumnType::Str => "str",
        }
    }

    /// The arrow type used for this kind of column.
    pub fn arrow_type(self) -> ArrowType {
        match self {
            ColumnType::F64 | ColumnType::OptF64 => ArrowType::Float64,
            ColumnType::I64 => ArrowType::Int64,
            ColumnType::Bool => ArrowType::Boolean,
            ColumnType::Str => ArrowType::Utf8,
        }
    }

    /// Whether the column may contain nulls.
    pub fn nullable(self) -> bool {
        matches!(self, ColumnType::OptF64)
    }

    fn tag(self) -> u8 {
        match self {
            ColumnType::F64 => 1,
            ColumnType::OptF64 => 2,
            ColumnType::I64 => 3,
            ColumnType::Bool => 4,
            ColumnType::Str => 5,
        }
    }
}

impl fmt::Display for ColumnType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The values of one column. Only `OptF64` can hold missing values.
#[derive(Debug, Clone)]
pub enum ColumnData {
    F64(Vec<f64>),
    /// f64 values that may be missing (e.g. a published reference value that
    /// only some rows have).
    OptF64(Vec<Option<f64>>),
    I64(Vec<i64>),
    Bool(Vec<bool>),
    Str(Vec<String>),
}

impl ColumnData {
    /// Number of values.
    pub fn len(&self) -> usize {
        match self {
            ColumnData::F64(v) => v.len(),
            ColumnData::OptF64(v) => v.len(),
            ColumnData::I64(v) => v.len(),
            ColumnData::Bool(v) => v.len(),
            ColumnData::Str(v) => v.len(),
        }
    }

    /// True when the column has no values.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The kind of values held.
    pub fn column_type(&self) -> ColumnType {
        match self {
            ColumnData::F64(_) => ColumnType::F64,
            ColumnData::OptF64(_) => ColumnType::OptF64,
            ColumnData::I64(_) => ColumnType::I64,
            ColumnData::Bool(_) => ColumnType::Bool,
            ColumnData::Str(_) => ColumnType::Str,
        }
    }

    /// An empty column of the given kind.
    pub fn empty(ty: ColumnType) -> Self {
        match ty {
            ColumnType::F64 => ColumnData::F64(Vec::new()),
            ColumnType::OptF64 => ColumnData::OptF64(Vec::new()),
            ColumnType::I64 => ColumnData::I64(Vec::new()),
            ColumnType::Bool => ColumnData::Bool(Vec::new()),
            ColumnType::Str => ColumnData::Str(Vec::new()),
        }
    }

    /// Room for `n` more values.
    fn reserve_exact(&mut self, n: usize) {
        match self {
            ColumnData::F64(a) => a.reserve_exact(n),
            ColumnData::OptF64(a) => a.reserve_exact(n),
            ColumnData::I64(a) => a.reserve_exact(n),
            ColumnData::Bool(a) => a.reserve_exact(n),
            ColumnData::Str(a) => a.reserve_exact(n),
        }
    }

    /// Appends the values of `other`, which must be of the same kind.
    fn extend_from(&mut self, other: &ColumnData) -> bool {
        match (self, other) {
            (ColumnData::F64(a), ColumnData::F64(b)) => a.extend_from_slice(b),
            (ColumnData::OptF64(a), ColumnData::OptF64(b)) => a.extend_from_slice(b),
            (ColumnData::I64(a), ColumnData::I64(b)) => a.extend_from_slice(b),
            (ColumnData::Bool(a), ColumnData::Bool(b)) => a.extend_from_slice(b),
            (ColumnData::Str(a), ColumnData::Str(b)) => a.extend_from_slice(b),
            _ => return false,
        }
        true
    }
}

/// Bitwise equality: floats compare by bit pattern (NaN == same NaN, 0.0 != -0.0).
impl PartialEq for ColumnData {
    fn eq(&self, other: &Self) -> bool {
        match (self, other) {
            (ColumnData::F64(a), ColumnData::F64(b)) => {
                a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
            }
            (ColumnData::OptF64(a), ColumnData::OptF64(b)) => {
                a.len() == b.len()
                    && a.iter()
                        .zip(b)
                        .all(|(x, y)| x.map(f64::to_bits) == y.map(f64::to_bits))
            }
            (ColumnData::I64(a), ColumnData::I64(b)) => a == b,
            (ColumnData::Bool(a), ColumnData::Bool(b)) => a == b,
            (ColumnData::Str(a), ColumnData::Str(b)) => a == b,
            _ => false,
        }
    }
}

impl Eq for ColumnData {}

/// One named column.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Column {
    pub name: String,
    pub data: ColumnData,
}

impl Column {
    pub fn new(name: impl Into<String>, data: ColumnData) -> Self {
        Column {
            name: name.into(),
            data,
        }
    }

    pub fn len(&self) -> usize {
        self.data.len()
    }

    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    pub fn column_type(&self) -> ColumnType {
        self.data.column_type()
    }
}

/// An ordered set of equally long, uniquely named columns. See the module
/// documentation for the supported types and conversions.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Table {
    columns: Vec<Column>,
}

/// Chaining builder for a [`Table`]; errors are collected and reported by
/// [`TableBuilder::build`].
#[derive(Debug, Default)]
#[must_use = "call .build() to get the table"]
pub struct TableBuilder {
    table: Table,
    error: Option<TableError>,
}

impl TableBuilder {
    /// Adds any column.
    pub fn with_column(mut self, name: &str, data: ColumnData) -> Self {
        if self.error.is_none()
            && let Err(e) = self.table.push(Column::new(name, data))
        {
            self.error = Some(e);
        }
        self
    }

    /// Adds an `f64` column.
    pub fn with_f64(self, name: &str, values: Vec<f64>) -> Self {
        self.with_column(name, ColumnData::F64(values))
    }

    /// Adds an `f64` column that may have missing values.
    pub fn with_opt_f64(self, name: &str, values: Vec<Option<f64>>) -> Self {
        self.with_column(name, ColumnData::OptF64(values))
    }

    /// Adds an `i64` column.
    pub fn with_i64(self, name: &str, values: Vec<i64>) -> Self {
        self.with_column(name, ColumnData::I64(values))
    }

    /// Adds a `bool` column.
    pub fn with_bool(self, name: &str, values: Vec<bool>) -> Self {
        self.with_column(name, ColumnData::Bool(values))
    }

    /// Adds a string column from anything that yields string-like items.
    pub fn with_str<I>(self, name: &str, values: I) -> Self
    where
        I: IntoIterator,
        I::Item: Into<String>,
    {
        let values = values.into_iter().map(Into::into).collect();
        self.with_column(name, ColumnData::Str(values))
    }

    /// Returns the table, or the first error met while adding columns.
    pub fn build(self) -> Result<Table, TableError> {
        match self.error {
            Some(e) => Err(e),
            None => Ok(self.table),
        }
    }
}

impl Table {
    /// An empty table: no columns, no rows.
    pub fn new() -> Self {
        Table::default()
    }

    /// Starts a [`TableBuilder`].
    pub fn builder() -> TableBuilder {
        TableBuilder::default()
    }

    /// Builds a table from columns, validating lengths and names.
    pub fn from_columns(columns: Vec<Column>) -> Result<Self, TableError> {
        let mut t = Table::new();
        for c in columns {
            t.push(c)?;
        }
        Ok(t)
    }

    /// Appends a column. Fails if its name is taken or its length differs from
    /// the table's existing columns (the first column sets the row count).
    pub fn push(&mut self, column: Column) -> Result<(), TableError> {
        if self.columns.iter().any(|c| c.name == column.name) {
            return Err(TableError::DuplicateColumn(column.name));
        }
        if let Some(first) = self.columns.first()
            && first.len() != column.len()
        {
            let found = column.len();
            return Err(TableError::LengthMismatch {
                column: column.name,
                expected: first.len(),
                found,
            });
        }
        self.columns.push(column);
        Ok(())
    }

    /// Number of rows (0 for a table without columns).
    pub fn num_rows(&self) -> usize {
        self.columns.first().map_or(0, Column::len)
    }

    /// Number of columns.
    pub fn num_columns(&self) -> usize {
        self.columns.len()
    }

    /// All columns, in order.
    pub fn columns(&self) -> &[Column] {
        &self.columns
    }

    /// Consumes the table, returning its columns.
    pub fn into_columns(self) -> Vec<Column> {
        self.columns
    }

    /// Column names, in order.
    pub fn column_names(&self) -> Vec<&str> {
        self.columns.iter().map(|c| c.name.as_str()).collect()
    }

    /// `(name, type)` for every column, in order.
    pub fn schema(&self) -> Vec<(String, ColumnType)> {
        self.columns
            .iter()
            .map(|c| (c.name.clone(), c.column_type()))
            .collect()
    }

    /// The column with this name, if any.
    pub fn column(&self, name: &str) -> Option<&Column> {
        self.columns.iter().find(|c| c.name == name)
    }

    /// The column with this name, or a [`TableError::NoSuchColumn`].
    pub fn require(&self, name: &str) -> Result<&Column, TableError> {
        self.column(name).ok_or_else(|| TableError::NoSuchColumn {
            name: name.to_string(),
            available: if self.columns.is_empty() {
                "(no columns)".to_string()
            } else {
                self.column_names().join(", ")
            },
        })
    }

    fn mismatch(c: &Column, expected: &'static str) -> TableError {
        TableError::TypeMismatch {
            column: c.name.clone(),
            expected,
            found: c.column_type(),
        }
    }

    /// The values of an `F64` column. (An `OptF64` column is a type mismatch:
    /// use [`Table::opt_f64s`].)
    pub fn f64s(&self, name: &str) -> Result<&[f64], TableError> {
        let c = self.require(name)?;
        match &c.data {
            ColumnData::F64(v) => Ok(v),
            _ => Err(Self::mismatch(c, "f64")),
        }
    }

    /// The values of an `OptF64` column.
    pub fn opt_f64s(&self, name: &str) -> Result<&[Option<f64>], TableError> {
        let c = self.require(name)?;
        match &c.data {
            ColumnData::OptF64(v) => Ok(v),
            _ => Err(Self::mismatch(c, "f64?")),
        }
    }

    /// The values of an `I64` column.
    pub fn i64s(&self, name: &str) -> Result<&[i64], TableError> {
        let c = self.require(name)?;
        match &c.data {
            ColumnData::I64(v) => Ok(v),
            _ => Err(Self::mismatch(c, "i64")),
        }
    }

    /// The values of a `Bool` column.
    pub fn bools(&self, name: &str) -> Result<&[bool], TableError> {
        let c = self.require(name)?;
        match &c.data {
            ColumnData::Bool(v) => Ok(v),
            _ => Err(Self::mismatch(c, "bool")),
        }
    }

    /// The values of a `Str` column.
    pub fn strs(&self, name: &str) -> Result<&[String], TableError> {
        let c = self.require(name)?;
        match &c.data {
            ColumnData::Str(v) => Ok(v),
            _ => Err(Self::mismatch(c, "str")),
        }
    }

    /// Room for `n` more rows in every column.
    pub fn reserve_rows(&mut self, n: usize) {
        for c in &mut self.columns {
            c.data.reserve_exact(n);
        }
    }

    /// Appends the rows of `other`, which must have the same column names and
    /// types in the same order. Appending to a table without columns copies
    /// `other`.
    pub fn append(&mut self, other: &Table) -> Result<(), TableError> {
        if self.columns.is_empty() {
            self.columns = other.columns.clone();
            return Ok(());
        }
        if self.schema() != other.schema() {
            return Err(TableError::SchemaMismatch(format!(
                "cannot append a table with columns [{}] to one with columns [{}]",
                describe(&other.schema()),
                describe(&self.schema())
            )));
        }
        for (a, b) in self.columns.iter_mut().zip(&other.columns) {
            // Schemas are equal, so the kinds match.
            let ok = a.data.extend_from(&b.data);
            debug_assert!(ok);
        }
        Ok(())
    }

    /// A blake3 hash (64 lowercase hex digits) of the table's content: column
    /// names, kinds and values, with floats taken bit for bit. Equal tables
    /// (in the sense of `PartialEq`) have equal fingerprints.
    pub fn fingerprint(&self) -> String {
        let mut h = blake3::Hasher::new();
        h.update(b"susplab-table-v1\0");
        h.update(&(self.columns.len() as u64).to_le_bytes());
        for c in &self.columns {
            h.update(&(c.name.len() as u64).to_le_bytes());
            h.update(c.name.as_bytes());
            h.update(&[c.column_type().tag()]);
            h.update(&(c.len() as u64).to_le_bytes());
            match &c.data {
                ColumnData::F64(v) => {
                    for x in v {
                        h.update(&x.to_bits().to_le_bytes());
                    }
                }
                ColumnData::OptF64(v) => {
                    for x in v {
                        match x {
                            Some(x) => {
                                h.update(&[1]);
                                h.update(&x.to_bits().to_le_bytes());
                            }
                            None => {
                                h.update(&[0]);
                            }
                        }
                    }
                }
                ColumnData::I64(v) => {
                    for x in v {
                        h.update(&x.to_le_bytes());
                    }
                }
                ColumnData::Bool(v) => {
                    for x in v {
                        h.update(&[u8::from(*x)]);
                    }
                }
                ColumnData::Str(v) => {
                    for s in v {
                        h.update(&(s.len() as u64).to_le_bytes());
                        h.update(s.as_bytes());
                    }
                }
            }
        }
        h.finalize().to_hex().to_string()
    }

    // ----------------------------------------------------------------- arrow

    /// The arrow schema [`Table::to_record_batch`] produces: `OptF64` columns
    /// are nullable, all others are not.
    pub fn arrow_schema(&self) -> SchemaRef {
        let fields: Vec<Field> = self
            .columns
            .iter()
            .map(|c| {
                let ty = c.column_type();
                Field::new(&c.name, ty.arrow_type(), ty.nullable())
            })
            .collect();
        Arc::new(Schema::new(fields))
    }

    /// Converts to one arrow record batch (see the module docs for types).
    pub fn to_record_batch(&self) -> Result<RecordBatch, TableError> {
        let arrays: Vec<ArrayRef> = self
            .columns
            .iter()
            .map(|c| -> ArrayRef {
                match &c.data {
                    ColumnData::F64(v) => Arc::new(Float64Array::from(v.clone())),
                    ColumnData::OptF64(v) => Arc::new(Float64Array::from(v.clone())),
                    ColumnData::I64(v) => Arc::new(Int64Array::from(v.clone())),
                    ColumnData::Bool(v) => Arc::new(BooleanArray::from(v.clone())),
                    ColumnData::Str(v) => Arc::new(StringArray::from_iter_values(v)),
                }
            })
            .collect();
        let options = RecordBatchOptions::new().with_row_count(Some(self.num_rows()));
        Ok(RecordBatch::try_new_with_options(
            self.arrow_schema(),
            arrays,
            &options,
        )?)
    }

    /// Converts one arrow record batch. A nullable `Float64` (or `Float32`)
    /// field becomes `OptF64`, a non-nullable one `F64`.
    pub fn from_record_batch(batch: &RecordBatch) -> Result<Table, TableError> {
        let schema = batch.schema();
        let mut table = Table::new();
        for (field, array) in schema.fields().iter().zip(batch.columns()) {
            let data = arrow_to_data(field, array.as_ref())?;
            table.push(Column::new(field.name().clone(), data))?;
        }
        Ok(table)
    }

    /// Converts and concatenates several record batches that share `schema`
    /// (as returned by a Parquet reader). With no batches, the result has the
    /// schema's columns and no rows.
    pub fn from_record_batches(
        schema: &Schema,
        batches: &[RecordBatch],
    ) -> Result<Table, TableError> {
        let mut table = Table::new();
        for field in schema.fields() {
            let ty = column_type_of_field(field)?;
            let mut data = ColumnData::empty(ty);
            // Sized once: a long table is not grown by doubling, which would
            // hold up to twice its values beside the batches.
            data.reserve_exact(batches.iter().map(RecordBatch::num_rows).sum());
            table.push(Column::new(field.name().clone(), data))?;
        }
        for batch in batches {
            let part = Table::from_record_batch(batch)?;
            if part.schema() != table.schema() {
                return Err(TableError::SchemaMismatch(format!(
                    "record batch has columns [{}] but the schema says [{}]",
                    describe(&part.schema()),
                    describe(&table.schema())
                )));
            }
            table.append(&part)?;
        }
        Ok(table)
    }

    // ---------------------------------------------------------------- polars

    /// Converts to a polars `DataFrame` (see the module docs for types).
    pub fn to_polars(&self) -> Result<pl::DataFrame, TableError> {
        let cols: Vec<pl::Column> = self
            .columns
            .iter()
            .map(|c| {
                let name = pl::PlSmallStr::from(c.name.as_str());
                match &c.data {
                    ColumnData::F64(v) => pl::Column::new(name, v.as_slice()),
                    ColumnData::OptF64(v) => pl::Column::new(name, v.as_slice()),
                    ColumnData::I64(v) => pl::Column::new(name, v.as_slice()),
                    ColumnData::Bool(v) => pl::Column::new(name, v.as_slice()),
                    ColumnData::Str(v) => pl::Column::new(name, v.as_slice()),
                }
            })
            .collect();
        Ok(pl::DataFrame::new(self.num_rows(), cols)?)
    }

    /// Converts a polars `DataFrame`. A `Float64`/`Float32` column with nulls
    /// becomes `OptF64`, without nulls `F64`.
    pub fn from_polars(df: &pl::DataFrame) -> Result<Table, TableError> {
        let mut table = Table::new();
        for c in df.columns() {
            let name = c.name().to_string();
            let s = c.as_materialized_series();
            let data = polars_to_data(&name, s)?;
            table.push(Column::new(name, data))?;
        }
        Ok(table)
    }

    /// Per-group summary statistics of the column `value`, grouped by the
    /// columns `keys`, computed with a polars lazy `group_by`.
    ///
    /// The result has the key columns (same names and kinds), then
    /// * `mean`: f64, the mean of the group's values,
    /// * `std`: f64, the sample standard deviation (ddof = 1),
    /// * `n`: i64, the number of values in the group,
    ///
    /// with one row per distinct key combination, sorted ascending by the keys
    /// in the given order (nulls last). `value` may be `f64`, `f64?` or `i64`;
    /// missing values of an `f64?` column are left out of all three
    /// statistics. Where a statistic is undefined (`std` with `n < 2`, `mean`
    /// with `n == 0`) it is NaN. A NaN value makes its group's mean and std
    /// NaN. With no keys the whole table is one group and the result has one
    /// row, even for an empty table.
    pub fn group_stats(&self, keys: &[&str], value: &str) -> Result<Table, TableError> {
        let vcol = self.require(value)?;
        if !matches!(
            vcol.column_type(),
            ColumnType::F64 | ColumnType::OptF64 | ColumnType::I64
        ) {
            return Err(Self::mismatch(vcol, "f64, f64? or i64"));
        }
        for (i, k) in keys.iter().enumerate() {
            self.require(k)?;
            if keys[..i].contains(k) {
                return Err(TableError::DuplicateColumn((*k).to_string()));
            }
            if ["mean", "std", "n"].contains(k) {
                return Err(TableError::DuplicateColumn((*k).to_string()));
            }
            if *k == value {
                return Err(TableError::SchemaMismatch(format!(
                    "column `{k}` cannot be both a group key and the aggregated value"
                )));
            }
        }

        // Only the needed columns go to polars.
        let mut sub = Table::new();
        for k in keys {
            sub.push(self.require(k)?.clone())?;
        }
        sub.push(vcol.clone())?;
        let df = sub.to_polars()?;

        let v = || pl::col(value).cast(pl::DataType::Float64);
        let aggs = [
            v().mean().alias("mean"),
            v().std(1).alias("std"),
            v().count().cast(pl::DataType::Int64).alias("n"),
        ];
        let lf = df.lazy();
        let out = if keys.is_empty() {
            lf.select(aggs).collect()?
        } else {
            let key_exprs: Vec<pl::Expr> = keys.iter().map(|k| pl::col(*k)).collect();
            let key_names: Vec<pl::PlSmallStr> =
                keys.iter().map(|k| pl::PlSmallStr::from(*k)).collect();
            lf.group_by(key_exprs)
                .agg(aggs)
                .sort(
                    key_names,
                    pl::SortMultipleOptions::default()
                        .with_maintain_order(true)
                        .with_nulls_last(true),
                )
                .collect()?
        };

        let raw = Table::from_polars(&out)?;
        // Restore the key kinds (an OptF64 key without nulls comes back as
        // F64) and make the statistics columns' kinds fixed.
        let mut result = Table::new();
        for (k, orig) in keys.iter().zip(&sub.columns) {
            let c = raw.require(k)?;
            let data = match (&c.data, orig.column_type()) {
                (ColumnData::F64(v), ColumnType::OptF64) => {
                    ColumnData::OptF64(v.iter().copied().map(Some).collect())
                }
                (d, _) => d.clone(),
            };
            result.push(Column::new(*k, data))?;
        }
        for stat in ["mean", "std"] {
            let c = raw.require(stat)?;
            let data = match &c.data {
                ColumnData::F64(v) => v.clone(),
                ColumnData::OptF64(v) => v.iter().map(|x| x.unwrap_or(f64::NAN)).collect(),
                _ => return Err(Self::mismatch(c, "f64")),
            };
            result.push(Column::new(stat, ColumnData::F64(data)))?;
        }
        result.push(Column::new("n", ColumnData::I64(raw.i64s("n")?.to_vec())))?;
        Ok(result)
    }
}

/// "name: type, name: type" for messages.
fn describe(schema: &[(String, ColumnType)]) -> String {
    schema
        .iter()
        .map(|(n, t)| format!("{n}: {t}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The table column kind a given arrow field converts to.
fn column_type_of_field(field: &Field) -> Result<ColumnType, TableError> {
    use ArrowType as T;
    Ok(match field.data_type() {
        T::Float64 | T::Float32 => {
            if field.is_nullable() {
                ColumnType::OptF64
            } else {
                ColumnType::F64
            }
        }
        T::Int8 | T::Int16 | T::Int32 | T::Int64 | T::UInt8 | T::UInt16 | T::UInt32 | T::UInt64 => {
            ColumnType::I64
        }
        T::Boolean => ColumnType::Bool,
        T::Utf8 | T::LargeUtf8 | T::Utf8View => ColumnType::Str,
        other => {
            return Err(TableError::UnsupportedType {
                column: field.name().clone(),
                dtype: format!("arrow {other}"),
            });
        }
    })
}

fn no_nulls(name: &str, kind: &'static str, array: &dyn Array) -> Result<(), TableError> {
    match array.null_count() {
        0 => Ok(()),
        count => Err(TableError::UnexpectedNulls {
            column: name.to_string(),
            kind,
            count,
        }),
    }
}

fn arrow_to_data(field: &Field, array: &dyn Array) -> Result<ColumnData, TableError> {
    use ArrowType as T;
    let name = field.name().as_str();
    let unsupported = || TableError::UnsupportedType {
        column: name.to_string(),
        dtype: format!("arrow {}", array.data_type()),
    };
    // Integer arrays of any width become i64.
    macro_rules! ints {
        ($t:ty) => {{
            let a = array.as_primitive_opt::<$t>().ok_or_else(unsupported)?;
            no_nulls(name, "i64", array)?;
            ColumnData::I64(a.values().iter().map(|&x| i64::from(x)).collect())
        }};
    }
    let floats = |values: Vec<Option<f64>>| {
        if field.is_nullable() || array.null_count() > 0 {
            ColumnData::OptF64(values)
        } else {
            ColumnData::F64(values.into_iter().map(|x| x.unwrap_or(f64::NAN)).collect())
        }
    };
    Ok(match array.data_type() {
        T::Float64 => {
            let a = array
                .as_primitive_opt::<Float64Type>()
                .ok_or_else(unsupported)?;
            if field.is_nullable() || a.null_count() > 0 {
                ColumnData::OptF64(a.iter().collect())
            } else {
                ColumnData::F64(a.values().to_vec())
            }
        }
        T::Float32 => {
            let a = array
                .as_primitive_opt::<Float32Type>()
                .ok_or_else(unsupported)?;
            floats(a.iter().map(|x| x.map(f64::from)).collect())
        }
        T::Int8 => ints!(Int8Type),
        T::Int16 => ints!(Int16Type),
        T::Int32 => ints!(Int32Type),
        T::Int64 => ints!(Int64Type),
        T::UInt8 => ints!(UInt8Type),
        T::UInt16 => ints!(UInt16Type),
        T::UInt32 => ints!(UInt32Type),
        T::UInt64 => {
            let a = array
                .as_primitive_opt::<UInt64Type>()
                .ok_or_else(unsupported)?;
            no_nulls(name, "i64", array)?;
            let mut out = Vec::with_capacity(a.len());
            for &x in a.values().iter() {
                out.push(i64::try_from(x).map_err(|_| TableError::IntegerOverflow {
                    column: name.to_string(),
                    value: x,
                })?);
            }
            ColumnData::I64(out)
        }
        T::Boolean => {
            let a = array.as_boolean_opt().ok_or_else(unsupported)?;
            no_nulls(name, "bool", array)?;
            ColumnData::Bool(a.values().iter().collect())
        }
        T::Utf8 => {
            let a = array.as_string_opt::<i32>().ok_or_else(unsupported)?;
            no_nulls(name, "str", array)?;
            ColumnData::Str((0..a.len()).map(|i| a.value(i).to_string()).collect())
        }
        T::LargeUtf8 => {
            let a = array.as_string_opt::<i64>().ok_or_else(unsupported)?;
            no_nulls(name, "str", array)?;
            ColumnData::Str((0..a.len()).map(|i| a.value(i).to_string()).collect())
        }
        T::Utf8View => {
            let a = array.as_string_view_opt().ok_or_else(unsupported)?;
            no_nulls(name, "str", array)?;
            ColumnData::Str((0..a.len()).map(|i| a.value(i).to_string()).collect())
        }
        _ => return Err(unsupported()),
    })
}

fn polars_to_data(name: &str, s: &pl::Series) -> Result<ColumnData, TableError> {
    use pl::DataType as D;
    let nulls = |kind: &'static str| -> Result<(), TableError> {
        match s.null_count() {
            0 => Ok(()),
            count => Err(TableError::UnexpectedNulls {
                column: name.to_string(),
                kind,
                count,
            }),
        }
    };
    Ok(match s.dtype() {
        D::Float64 | D::Float32 => {
            let owned;
            let s64 = if matches!(s.dtype(), D::Float64) {
                s
            } else {
                owned = s.cast(&D::Float64)?;
                &owned
            };
            let ca = s64.f64()?;
            if ca.null_count() > 0 {
                ColumnData::OptF64(ca.iter().collect())
            } else {
                ColumnData::F64(ca.into_no_null_iter().collect())
            }
        }
        D::Int64 => {
            nulls("i64")?;
            ColumnData::I64(s.i64()?.into_no_null_iter().collect())
        }
        D::Int8 | D::Int16 | D::Int32 | D::UInt8 | D::UInt16 | D::UInt32 | D::UInt64 => {
            nulls("i64")?;
            let wide = s
                .strict_cast(&D::Int64)
                .map_err(|_| TableError::UnsupportedType {
                    column: name.to_string(),
                    dtype: format!("polars {} with values outside the i64 range", s.dtype()),
                })?;
            ColumnData::I64(wide.i64()?.into_no_null_iter().collect())
        }
        D::Boolean => {
            nulls("bool")?;
            ColumnData::Bool(s.bool()?.into_no_null_iter().collect())
        }
        D::String => {
            nulls("str")?;
            ColumnData::Str(s.str()?.into_no_null_iter().map(str::to_string).collect())
        }
        other => {
            return Err(TableError::UnsupportedType {
                column: name.to_string(),
                dtype: format!("polars {other}"),
            });
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Table {
        Table::builder()
            .with_f64(
                "x",
                vec![
                    1.5,
                    -0.0,
                    0.0,
                    f64::NAN,
                    f64::from_bits(0x7ff8_dead_beef_0001),
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                    f64::MIN_POSITIVE / 2.0,
                ],
            )
            .with_opt_f64(
                "published",
                vec![
                    Some(1.0),
                    None,
                    Some(-0.0),
                    None,
                    Some(f64::NAN),
                    None,
                    Some(2.5),
                    None,
                ],
            )
            .with_i64("seed", vec![0, 1, -1, i64::MAX, i64::MIN, 42, 7, 8])
            .with_bool(
                "ok",
                vec![true, false, true, true, false, false, true, false],
            )
            .with_str("name", ["a", "", "ünïcødé", "x y", "b", "c", "d", "e"])
            .build()
            .unwrap()
    }

    fn bits(v: &[f64]) -> Vec<u64> {
        v.iter().map(|x| x.to_bits()).collect()
    }

    #[test]
    fn builder_validates_lengths_and_names() {
        let e = Table::builder()
            .with_f64("a", vec![1.0, 2.0])
            .with_i64("b", vec![1])
            .build()
            .unwrap_err();
        assert!(matches!(
            e,
            TableError::LengthMismatch { ref column, expected: 2, found: 1 } if column == "b"
        ));
        let e = Table::builder()
            .with_f64("a", vec![1.0])
            .with_i64("a", vec![1])
            .build()
            .unwrap_err();
        assert!(matches!(e, TableError::DuplicateColumn(ref n) if n == "a"));
        let mut t = Table::new();
        t.push(Column::new("a", ColumnData::Bool(vec![true])))
            .unwrap();
        assert!(t.push(Column::new("b", ColumnData::Bool(vec![]))).is_err());
        assert_eq!(t.num_rows(), 1);
        assert_eq!(t.num_columns(), 1);
    }

    #[test]
    fn accessors_check_names_and_types() {
        let t = sample();
        assert_eq!(t.num_rows(), 8);
        assert_eq!(t.i64s("seed").unwrap()[3], i64::MAX);
        assert_eq!(t.strs("name").unwrap()[2], "ünïcødé");
        assert!(t.bools("ok").unwrap()[0]);
        assert_eq!(t.opt_f64s("published").unwrap()[1], None);
        let e = t.f64s("published").unwrap_err();
        assert!(matches!(e, TableError::TypeMismatch { .. }), "{e}");
        let e = t.f64s("nope").unwrap_err();
        assert!(
            e.to_string().contains("x, published, seed, ok, name"),
            "{e}"
        );
        assert_eq!(
            t.column_names(),
            vec!["x", "published", "seed", "ok", "name"]
        );
    }

    #[test]
    fn equality_is_bitwise() {
        let a = Table::builder()
            .with_f64("x", vec![f64::NAN])
            .build()
            .unwrap();
        let b = Table::builder()
            .with_f64("x", vec![f64::NAN])
            .build()
            .unwrap();
        assert_eq!(a, b);
        assert_eq!(a.fingerprint(), b.fingerprint());
        let z = Table::builder().with_f64("x", vec![0.0]).build().unwrap();
        let nz = Table::builder().with_f64("x", vec![-0.0]).build().unwrap();
        assert_ne!(z, nz);
        assert_ne!(z.fingerprint(), nz.fingerprint());
        let o = Table::builder()
            .with_opt_f64("x", vec![Some(0.0)])
            .build()
            .unwrap();
        assert_ne!(z, o);
        assert_ne!(z.fingerprint(), o.fingerprint());
        assert_eq!(sample().fingerprint().len(), 64);
    }

    #[test]
    fn record_batch_round_trip_is_exact() {
        let t = sample();
        let rb = t.to_record_batch().unwrap();
        assert_eq!(rb.num_rows(), 8);
        assert!(rb.schema().field(1).is_nullable());
        assert!(!rb.schema().field(0).is_nullable());
        let back = Table::from_record_batch(&rb).unwrap();
        assert_eq!(back, t);
        assert_eq!(bits(back.f64s("x").unwrap()), bits(t.f64s("x").unwrap()));
    }

    #[test]
    fn record_batch_round_trip_of_empty_tables() {
        let none = Table::new();
        let rb = none.to_record_batch().unwrap();
        assert_eq!((rb.num_rows(), rb.num_columns()), (0, 0));
        assert_eq!(Table::from_record_batch(&rb).unwrap(), none);

        let empty = Table::builder()
            .with_f64("a", vec![])
            .with_opt_f64("b", vec![])
            .with_i64("c", vec![])
            .with_bool("d", vec![])
            .with_str("e", Vec::<String>::new())
            .build()
            .unwrap();
        let rb = empty.to_record_batch().unwrap();
        let back = Table::from_record_batch(&rb).unwrap();
        assert_eq!(back, empty);
        assert_eq!(back.num_rows(), 0);
        assert_eq!(back.schema(), empty.schema());
        let via_batches = Table::from_record_batches(&rb.schema(), &[]).unwrap();
        assert_eq!(via_batches, empty);
    }

    #[test]
    fn several_batches_concatenate() {
        let t = sample();
        let rb = t.to_record_batch().unwrap();
        let (a, b) = (rb.slice(0, 3), rb.slice(3, 5));
        let back = Table::from_record_batches(&rb.schema(), &[a, b]).unwrap();
        assert_eq!(back, t);

        let other = Table::builder().with_f64("x", vec![1.0]).build().unwrap();
        let e = Table::from_record_batches(&rb.schema(), &[other.to_record_batch().unwrap()])
            .unwrap_err();
        assert!(matches!(e, TableError::SchemaMismatch(_)), "{e}");
    }

    #[test]
    fn arrow_widening_and_rejections() {
        use arrow::array::{Int32Array, UInt64Array};
        let schema = Arc::new(Schema::new(vec![
            Field::new("i", ArrowType::Int32, false),
            Field::new("u", ArrowType::UInt64, false),
        ]));
        let rb = RecordBatch::try_new(
            schema.clone(),
            vec![
                Arc::new(Int32Array::from(vec![-3, 4])),
                Arc::new(UInt64Array::from(vec![5, 6])),
            ],
        )
        .unwrap();
        let t = Table::from_record_batch(&rb).unwrap();
        assert_eq!(t.i64s("i").unwrap(), &[-3, 4]);
        assert_eq!(t.i64s("u").unwrap(), &[5, 6]);

        let rb = RecordBatch::try_new(
            schema,
            vec![
                Arc::new(Int32Array::from(vec![1])),
                Arc::new(UInt64Array::from(vec![u64::MAX])),
            ],
        )
        .unwrap();
        assert!(matches!(
            Table::from_record_batch(&rb),
            Err(TableError::IntegerOverflow { .. })
        ));

        let schema = Arc::new(Schema::new(vec![Field::new("i", ArrowType::Int64, true)]));
        let rb = RecordBatch::try_new(
            schema,
            vec![Arc::new(Int64Array::from(vec![Some(1), None]))],
        )
        .unwrap();
        assert!(matches!(
            Table::from_record_batch(&rb),
            Err(TableError::UnexpectedNulls { count: 1, .. })
        ));

        let schema = Arc::new(Schema::new(vec![Field::new("d", ArrowType::Date32, false)]));
        let rb = RecordBatch::try_new(
            schema,
            vec![Arc::new(arrow::array::Date32Array::from(vec![1]))],
        )
        .unwrap();
        assert!(matches!(
            Table::from_record_batch(&rb),
            Err(TableError::UnsupportedType { .. })
        ));
    }

    #[test]
    fn polars_round_trip_is_exact() {
        let t = sample();
        let df = t.to_polars().unwrap();
        assert_eq!(df.height(), 8);
        assert_eq!(df.width(), 5);
        let back = Table::from_polars(&df).unwrap();
        assert_eq!(back, t);
        assert_eq!(bits(back.f64s("x").unwrap()), bits(t.f64s("x").unwrap()));
    }

    #[test]
    fn polars_round_trip_of_empty_tables_and_full_options() {
        let none = Table::new();
        let df = none.to_polars().unwrap();
        assert_eq!(df.shape(), (0, 0));
        assert_eq!(Table::from_polars(&df).unwrap(), none);

        let empty = Table::builder()
            .with_f64("a", vec![])
            .with_i64("c", vec![])
            .with_bool("d", vec![])
            .with_str("e", Vec::<String>::new())
            .build()
            .unwrap();
        let back = Table::from_polars(&empty.to_polars().unwrap()).unwrap();
        assert_eq!(back, empty);

        // Documented: polars has no nullable flag, so an OptF64 column with no
        // nulls comes back as F64 with the same values.
        let full = Table::builder()
            .with_opt_f64("p", vec![Some(1.0), Some(-0.0)])
            .build()
            .unwrap();
        let back = Table::from_polars(&full.to_polars().unwrap()).unwrap();
        assert_eq!(bits(back.f64s("p").unwrap()), bits(&[1.0, -0.0]));
    }

    #[test]
    fn polars_integer_widening() {
        let df =
            pl::DataFrame::new(2, vec![pl::Column::new("u".into(), &[3u32, 4u32][..])]).unwrap();
        let t = Table::from_polars(&df).unwrap();
        assert_eq!(t.i64s("u").unwrap(), &[3, 4]);
    }

    /// Direct, obviously correct group statistics used to check polars.
    fn direct_stats(
        t: &Table,
        key_a: &str,
        key_b: &str,
        value: &str,
    ) -> Vec<(String, i64, f64, f64, i64)> {
        use std::collections::BTreeMap;
        let a = t.strs(key_a).unwrap();
        let b = t.i64s(key_b).unwrap();
        let v = t.f64s(value).unwrap();
        let mut groups: BTreeMap<(String, i64), Vec<f64>> = BTreeMap::new();
        for i in 0..t.num_rows() {
            groups.entry((a[i].clone(), b[i])).or_default().push(v[i]);
        }
        groups
            .into_iter()
            .map(|((a, b), xs)| {
                let n = xs.len() as f64;
                let mean = xs.iter().sum::<f64>() / n;
                let std = if xs.len() < 2 {
                    f64::NAN
                } else {
                    (xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
                };
                (a, b, mean, std, xs.len() as i64)
            })
            .collect()
    }

    fn close(a: f64, b: f64) -> bool {
        (a.is_nan() && b.is_nan()) || (a - b).abs() <= 1e-12 * (1.0 + b.abs())
    }

    #[test]
    fn group_stats_hand_computed() {
        // Monte-Carlo-like: controller × seed-batch, metric per run. Rows are
        // deliberately out of key order.
        let t = Table::builder()
            .with_str(
                "controller",
                [
                    "skyhook", "passive", "skyhook", "passive", "passive", "skyhook", "lqr",
                ],
            )
            .with_i64("speed", vec![20, 20, 20, 20, 10, 20, 20])
            .with_f64("rms", vec![1.0, 2.0, 3.0, 4.0, 5.0, 5.0, 7.0])
            .with_i64("seed", vec![1, 2, 3, 4, 5, 6, 7])
            .build()
            .unwrap();
        let s = t.group_stats(&["controller", "speed"], "rms").unwrap();
        assert_eq!(
            s.column_names(),
            vec!["controller", "speed", "mean", "std", "n"]
        );
        assert_eq!(
            s.strs("controller").unwrap(),
            &["lqr", "passive", "passive", "skyhook"]
        );
        assert_eq!(s.i64s("speed").unwrap(), &[20, 10, 20, 20]);
        assert_eq!(s.i64s("n").unwrap(), &[1, 1, 2, 3]);
        let mean = s.f64s("mean").unwrap();
        let std = s.f64s("std").unwrap();
        // lqr: single value 7 → std undefined.
        assert_eq!(mean[0], 7.0);
        assert!(std[0].is_nan());
        // passive@10: single value 5.
        assert_eq!(mean[1], 5.0);
        assert!(std[1].is_nan());
        // passive@20: {2, 4} → mean 3, sample var 2, std √2.
        assert!(close(mean[2], 3.0));
        assert!(close(std[2], 2f64.sqrt()));
        // skyhook@20: {1, 3, 5} → mean 3, sample var 4, std 2.
        assert!(close(mean[3], 3.0));
        assert!(close(std[3], 2.0));

        // Whole table as one group: mean 27/7.
        let all = t.group_stats(&[], "rms").unwrap();
        assert_eq!(all.num_rows(), 1);
        assert!(close(all.f64s("mean").unwrap()[0], 27.0 / 7.0));
        assert_eq!(all.i64s("n").unwrap(), &[7]);

        // Integer values are accepted.
        let by_seed = t.group_stats(&["controller"], "seed").unwrap();
        assert!(close(by_seed.f64s("mean").unwrap()[0], 7.0));
    }

    #[test]
    fn group_stats_matches_direct_computation() {
        // A deterministic pseudo-random table (LCG), many groups.
        let mut state: u64 = 0x5eed;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let rows = 500;
        let mut ctrl = Vec::new();
        let mut speed = Vec::new();
        let mut metric = Vec::new();
        for _ in 0..rows {
            let c = ["passive", "skyhook", "groundhook", "lqr"][(next() * 4.0) as usize];
            ctrl.push(c.to_string());
            speed.push([10, 20, 30][(next() * 3.0) as usize]);
            metric.push(next() * 10.0 - 3.0);
        }
        let t = Table::builder()
            .with_str("controller", ctrl)
            .with_i64("speed", speed)
            .with_f64("metric", metric)
            .build()
            .unwrap();
        let s = t.group_stats(&["controller", "speed"], "metric").unwrap();
        let expect = direct_stats(&t, "controller", "speed", "metric");
        assert_eq!(s.num_rows(), expect.len());
        let (c, sp, m, sd, n) = (
            s.strs("controller").unwrap(),
            s.i64s("speed").unwrap(),
            s.f64s("mean").unwrap(),
            s.f64s("std").unwrap(),
            s.i64s("n").unwrap(),
        );
        for (i, (ec, esp, em, esd, en)) in expect.iter().enumerate() {
            assert_eq!(&c[i], ec);
            assert_eq!(sp[i], *esp);
            assert_eq!(n[i], *en);
            assert!(close(m[i], *em), "mean {} vs {}", m[i], em);
            assert!(close(sd[i], *esd), "std {} vs {}", sd[i], esd);
        }
        // Deterministic: the same call gives the same table, bit for bit.
        assert_eq!(
            t.group_stats(&["controller", "speed"], "metric").unwrap(),
            s
        );
    }

    #[test]
    fn group_stats_with_missing_values_and_bad_arguments() {
        let t = Table::builder()
            .with_str("k", ["a", "a", "a", "b"])
            .with_opt_f64("p", vec![Some(1.0), None, Some(3.0), None])
            .build()
            .unwrap();
        let s = t.group_stats(&["k"], "p").unwrap();
        assert_eq!(s.i64s("n").unwrap(), &[2, 0]);
        assert_eq!(s.f64s("mean").unwrap()[0], 2.0);
        assert!(s.f64s("mean").unwrap()[1].is_nan());
        assert!(s.f64s("std").unwrap()[1].is_nan());

        assert!(t.group_stats(&["k"], "zzz").is_err());
        assert!(t.group_stats(&["k"], "k").is_err());
        assert!(t.group_stats(&["k", "k"], "p").is_err());
        let empty = Table::builder()
            .with_str("k", Vec::<String>::new())
            .with_f64("v", vec![])
            .build()
            .unwrap();
        let s = empty.group_stats(&["k"], "v").unwrap();
        assert_eq!(s.num_rows(), 0);
        assert_eq!(s.column_names(), vec!["k", "mean", "std", "n"]);
    }
}
