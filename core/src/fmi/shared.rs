//! What every instance of one model shares: its variable table, the lookup
//! from value references into it, and its GUID. They depend on the model
//! alone, and building them is most of what an instance would otherwise cost
//! to create (some 900 allocations and 47 kB per instance).
//!
//! The first instance of a model builds them and the last one to be freed
//! frees them, so that nothing is left allocated once every instance is gone
//! (a table kept for the whole process would be memory still reachable at
//! exit, which `tests/python/test_valgrind.py` refuses).

use std::any::Any;
use std::ops::Deref;
use std::sync::{Arc, Mutex, PoisonError};

use crate::variables::{guid_of, FmuModel, Variable};

/// The tables of one model.
pub struct ModelTable<M> {
    /// The variables, in the order of the model description.
    pub variables: Vec<Variable<M>>,
    /// Per base type, value reference -> index into `variables`.
    pub lookup: [Vec<Option<u32>>; 3],
    /// The GUID of the model description.
    pub guid: String,
}

impl<M: FmuModel> ModelTable<M> {
    fn build() -> Self {
        let variables = M::variables();
        let mut lookup: [Vec<Option<u32>>; 3] = Default::default();
        for (index, v) in variables.iter().enumerate() {
            let table = &mut lookup[v.base_type() as usize];
            let vr = v.value_reference as usize;
            if table.len() <= vr {
                table.resize(vr + 1, None);
            }
            table[vr] = Some(index as u32);
        }
        let guid = guid_of(&variables);
        Self {
            variables,
            lookup,
            guid,
        }
    }
}

/// The tables of every model that has instances, each also held by them.
static TABLES: Mutex<Vec<Arc<dyn Any + Send + Sync>>> = Mutex::new(Vec::new());

fn tables() -> std::sync::MutexGuard<'static, Vec<Arc<dyn Any + Send + Sync>>> {
    // A panic never leaves the list half-changed (each change is one push or
    // one retain), so a poisoned lock is still a consistent list.
    TABLES.lock().unwrap_or_else(PoisonError::into_inner)
}

/// An instance's hold on its model's tables: the same tables for every
/// instance of the model, freed with the last hold.
pub struct SharedTable<M: FmuModel> {
    // `Some` until dropped: the drop gives it up under the lock.
    table: Option<Arc<ModelTable<M>>>,
}

impl<M: FmuModel> SharedTable<M> {
    /// The tables of model `M`, built if no instance of it holds them.
    pub fn acquire() -> Self {
        let mut tables = tables();
        let existing = tables
            .iter()
            .find_map(|t| Arc::clone(t).downcast::<ModelTable<M>>().ok());
        let table = existing.unwrap_or_else(|| {
            let table = Arc::new(ModelTable::<M>::build());
            tables.push(Arc::clone(&table) as Arc<dyn Any + Send + Sync>);
            table
        });
        Self { table: Some(table) }
    }
}

impl<M: FmuModel> Deref for SharedTable<M> {
    type Target = ModelTable<M>;

    fn deref(&self) -> &ModelTable<M> {
        self.table.as_ref().expect("held until dropped")
    }
}

impl<M: FmuModel> Drop for SharedTable<M> {
    fn drop(&mut self) {
        // Under the lock, so that no other hold is taken or given up in
        // between: the list's own reference and this one are the last two.
        let mut tables = tables();
        if let Some(table) = self.table.take() {
            let last = Arc::strong_count(&table) == 2;
            drop(table);
            if last {
                tables.retain(|t| !t.is::<ModelTable<M>>());
                if tables.is_empty() {
                    // Frees the list's buffer too: nothing left at exit.
                    *tables = Vec::new();
                }
            }
        }
    }
}
