/* tslint:disable */
/* eslint-disable */
export const memory: WebAssembly.Memory;
export const __wbg_encodedobservation_free: (a: number, b: number) => void;
export const __wbg_worldmodel_free: (a: number, b: number) => void;
export const compareObjects: (a: any, b: any, c: number, d: number) => [number, number, number];
export const encodedobservation_length: (a: number) => number;
export const worldmodel_encode: (a: number, b: any) => [number, number, number];
export const worldmodel_fromBytes: (a: any) => [number, number, number];
export const worldmodel_info: (a: number) => [number, number, number];
export const worldmodel_numerics: (a: number) => [number, number];
export const worldmodel_predict: (a: number, b: any, c: any) => [number, number, number];
export const worldmodel_predictBatch: (a: number, b: any, c: any) => [number, number, number];
export const worldmodel_predictEncoded: (a: number, b: number, c: any) => [number, number, number];
export const worldmodel_predictPrefixes: (a: number, b: any, c: any) => [number, number, number];
export const worldmodel_setNumerics: (a: number, b: any) => [number, number];
export const __wbindgen_malloc: (a: number, b: number) => number;
export const __wbindgen_realloc: (a: number, b: number, c: number, d: number) => number;
export const __wbindgen_free: (a: number, b: number, c: number) => void;
export const __wbindgen_exn_store: (a: number) => void;
export const __externref_table_alloc: () => number;
export const __wbindgen_externrefs: WebAssembly.Table;
export const __externref_table_dealloc: (a: number) => void;
export const __wbindgen_start: () => void;
