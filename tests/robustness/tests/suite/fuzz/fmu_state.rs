//! The FMU-state calls a sequence draws: get, set, free, serialize and deserialize, valid and hostile.

use super::*;
use fmi2::state as sm;
use std::ffi::c_void;
use std::os::raw::c_char;

fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= *b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

impl Seq {
    pub(super) fn fmu_state(&mut self) -> R {
        let Call { state, before, c, api } = self.start();
        let legal_state = sm::GET_FMU_STATE.contains(state);
        let op = self.g.below(10);
        unsafe {
            match op {
                0 | 1 => {
                    // get: new, in place, or NULL argument
                    let mode = self.g.below(6);
                    if mode == 0 {
                        let st = (api.get_fmu_state)(c, std::ptr::null_mut());
                        return self.check("GetFMUstate(NULL)", st, Exp::Refuse, before);
                    }
                    if mode == 1 && !self.states.is_empty() {
                        let i = self.g.below(self.states.len());
                        let mut p = self.states[i].0;
                        let st = (api.get_fmu_state)(c, &mut p);
                        self.check_in("GetFMUstate(in place)", st, legal_state, before)?;
                        ensure!(p == self.states[i].0, "GetFMUstate in place moved the state");
                        if st <= WARNING {
                            self.states[i].1 = self.sh.s;
                        }
                        return Ok(());
                    }
                    let mut p: *mut c_void = std::ptr::null_mut();
                    let st = (api.get_fmu_state)(c, &mut p);
                    self.check_in("GetFMUstate", st, legal_state, before)?;
                    if st <= WARNING {
                        ensure!(!p.is_null(), "GetFMUstate: OK but NULL");
                        self.states.push((p, self.sh.s));
                    }
                }
                2 | 3 => {
                    // set: a live state, NULL, or a foreign pointer
                    let mut foreign = [0u64; 8];
                    let (p, saved) = match self.g.below(8) {
                        0 => (std::ptr::null_mut(), None),
                        1 => (foreign.as_mut_ptr() as *mut c_void, None),
                        _ if !self.states.is_empty() => {
                            let i = self.g.below(self.states.len());
                            (self.states[i].0, Some(self.states[i].1))
                        }
                        _ => (std::ptr::null_mut(), None),
                    };
                    let st = (api.set_fmu_state)(c, p);
                    let legal = legal_state && saved.is_some();
                    self.check_in(&format!("SetFMUstate({})", saved.map_or("bad", |_| "live")), st, legal, before)?;
                    if st <= WARNING {
                        self.sh.s = saved.expect("accepted only a live state");
                    }
                }
                4 => {
                    // free: a live state, a NULL state, a NULL argument
                    match self.g.below(5) {
                        0 => {
                            let st = (api.free_fmu_state)(c, std::ptr::null_mut());
                            self.check("FreeFMUstate(NULL)", st, Exp::Refuse, before)?;
                        }
                        1 => {
                            let mut p: *mut c_void = std::ptr::null_mut();
                            let st = (api.free_fmu_state)(c, &mut p);
                            self.check_in("FreeFMUstate(&NULL)", st, legal_state, before)?;
                        }
                        _ if !self.states.is_empty() => {
                            let i = self.g.below(self.states.len());
                            let mut p = self.states[i].0;
                            let st = (api.free_fmu_state)(c, &mut p);
                            self.check_in("FreeFMUstate(live)", st, legal_state, before)?;
                            if st <= WARNING {
                                ensure!(p.is_null(), "FreeFMUstate did not clear the pointer");
                                self.states.swap_remove(i);
                            }
                        }
                        _ => {}
                    }
                }
                5 | 6 => {
                    // size + serialize (exact, short, NULL buffer, NULL size)
                    let (p, saved) = if !self.states.is_empty() && self.g.chance(0.9) {
                        let i = self.g.below(self.states.len());
                        (self.states[i].0, Some(self.states[i].1))
                    } else {
                        (std::ptr::null_mut(), None)
                    };
                    if self.g.chance(0.05) {
                        let st = (api.serialized_fmu_state_size)(c, p, std::ptr::null_mut());
                        return self.check("SerializedFMUstateSize(size NULL)", st, Exp::Refuse, before);
                    }
                    let mut n = 0usize;
                    let st = (api.serialized_fmu_state_size)(c, p, &mut n);
                    let legal = legal_state && saved.is_some();
                    self.check_in("SerializedFMUstateSize", st, legal, before)?;
                    if st > WARNING {
                        return Ok(());
                    }
                    let before = self.inst.log_len();
                    let mode = self.g.below(8);
                    let size = if mode == 0 { n.saturating_sub(1 + self.g.below(n.max(1))) } else { n };
                    let mut buf = vec![0u8; n + 8];
                    let bp = if mode == 1 { std::ptr::null_mut() } else { buf.as_mut_ptr() as *mut c_char };
                    let st = (api.serialize_fmu_state)(c, p, bp, size);
                    let legal = mode > 1;
                    self.check(
                        &format!("SerializeFMUstate(size {size} of {n}, mode {mode})"),
                        st,
                        Exp::legal(legal),
                        before,
                    )?;
                    ensure!(buf[n..].iter().all(|b| *b == 0), "SerializeFMUstate wrote past the size it gave");
                    if st <= WARNING {
                        buf.truncate(n);
                        self.bufs.push((buf, saved.unwrap()));
                    }
                }
                _ => self.deserialize()?,
            }
        }
        Ok(())
    }

    pub(super) unsafe fn deserialize(&mut self) -> R {
        let Call { state, before, c, api } = self.start();
        let legal_state = sm::DESERIALIZE_FMU_STATE.contains(state);
        let Some((good, saved)) = (!self.bufs.is_empty()).then(|| self.bufs[self.g.below(self.bufs.len())].clone())
        else {
            return Ok(());
        };
        let mut bytes = good.clone();
        // 0 intact, 1 truncated, 2 extended, 3 one byte flipped, 4 garbage, 5 empty, 6 NULL buffer,
        // 7 NULL FMUstate argument, 8 payload mutated with a recomputed checksum (may decode)
        let mode = self.g.below(10).min(9);
        let mut null_buf = false;
        let mut null_arg = false;
        match mode {
            1 => bytes.truncate(self.g.below(bytes.len())),
            2 => bytes.push(self.g.next_u64() as u8),
            3 => {
                let i = self.g.below(bytes.len());
                bytes[i] ^= 1 + self.g.below(255) as u8;
            }
            4 => {
                let n = self.g.below(200);
                bytes = (0..n).map(|_| self.g.next_u64() as u8).collect();
            }
            5 => bytes.clear(),
            6 => null_buf = true,
            7 => null_arg = true,
            8 | 9 if bytes.len() > 36 => {
                for _ in 0..1 + self.g.below(4) {
                    let i = 36 + self.g.below(bytes.len() - 36);
                    bytes[i] = self.g.next_u64() as u8;
                }
                let sum = fnv1a(&bytes[36..]);
                bytes[28..36].copy_from_slice(&sum.to_le_bytes());
            }
            _ => {}
        }
        let crafted = matches!(mode, 8 | 9) && bytes != good;
        let in_place = !self.states.is_empty() && self.g.chance(0.3);
        let idx = if in_place { self.g.below(self.states.len()) } else { 0 };
        let mut p: *mut c_void = if in_place { self.states[idx].0 } else { std::ptr::null_mut() };
        let bp = if null_buf { std::ptr::null() } else { bytes.as_ptr() as *const c_char };
        let arg = if null_arg { std::ptr::null_mut() } else { &mut p as *mut *mut c_void };
        let st = (api.deserialize_fmu_state)(c, bp, bytes.len(), arg);
        let exp = match (legal_state, mode) {
            (false, _) => Exp::Refuse,
            (true, 0) => Exp::Accept,
            (true, 8 | 9) if crafted => Exp::Any,
            (true, 8 | 9) => Exp::Accept,
            _ => Exp::Refuse,
        };
        self.check(
            &format!(
                "DeSerializeFMUstate(mode {mode}, {} of {} bytes, in_place {in_place}) in {state:?}",
                bytes.len(),
                good.len()
            ),
            st,
            exp,
            before,
        )?;
        if st <= WARNING {
            let s = Saved { crafted: saved.crafted || crafted, ..saved };
            if in_place {
                ensure!(p == self.states[idx].0, "DeSerializeFMUstate in place moved the state");
                self.states[idx].1 = s;
            } else {
                ensure!(!p.is_null(), "DeSerializeFMUstate: OK but NULL");
                self.states.push((p, s));
            }
        }
        Ok(())
    }
}
